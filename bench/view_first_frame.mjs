// SPDX-License-Identifier: MIT
// Time to the first frame of an `hdrtone view` page in headless chromium (SwiftShader): the
// page's own performance.now() when its first frame is drawn and finished (gl.finish), from
// navigation start, and the wall time node sees from page.goto to that moment. Each run opens
// a fresh page; prints one JSON line per run.
//   node bench/view_first_frame.mjs PAGE.html NODE_MODULES_DIR RUNS
import path from 'node:path';
import {findChromium, launch} from '../tests/view/browser.mjs';

const [html, nodeModules, runs = '5'] = process.argv.slice(2);
const browser = await launch(nodeModules, findChromium());
try {
    for (let i = 0; i < Number(runs); ++i) {
        const page = await browser.newPage();
        await page.setViewport({width: 1600, height: 900, deviceScaleFactor: 1});
        const requests = [];
        const cdp = await page.createCDPSession();
        await cdp.send('Network.enable');
        cdp.on('Network.requestWillBeSent', (e) => requests.push(e.request.url));
        const t0 = Date.now();
        await page.goto('file://' + path.resolve(html), {waitUntil: 'domcontentloaded'});
        const r = await page.evaluate(() => window.hdrtoneView.ready);
        console.log(JSON.stringify({run: i, ...r, wall_ms: Date.now() - t0, requests: requests.length}));
        await page.close();
    }
} finally {
    await browser.close();
}
