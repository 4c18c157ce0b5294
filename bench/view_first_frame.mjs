// SPDX-License-Identifier: MIT
// Time to the first frame of `hdrtone view` pages in headless chromium (SwiftShader): the
// page's own performance.now() when its first frame is drawn and finished (gl.finish), from
// navigation start, with the page's marks of the steps before it, and the wall time node sees
// from page.goto to that moment. Each run opens a fresh page; with several pages, one browser
// opens them in turn (A B A B ...), so that a loaded machine weighs on them alike. Prints one
// JSON line per run (with the load average) and the median first frame of each page.
//   node bench/view_first_frame.mjs PAGE.html NODE_MODULES_DIR RUNS [PAGE2.html ...]
import os from 'node:os';
import path from 'node:path';
import {findChromium, launch} from '../tests/view/browser.mjs';

const [html, nodeModules, runs = '5', ...others] = process.argv.slice(2);
const pages = [html, ...others];
const browser = await launch(nodeModules, findChromium());
const times = pages.map(() => []);
try {
    for (let i = 0; i < Number(runs); ++i) {
        for (const [k, file] of pages.entries()) {
            const page = await browser.newPage();
            await page.setViewport({width: 1600, height: 900, deviceScaleFactor: 1});
            const requests = [];
            const cdp = await page.createCDPSession();
            await cdp.send('Network.enable');
            cdp.on('Network.requestWillBeSent', (e) => requests.push(e.request.url));
            const t0 = Date.now();
            await page.goto('file://' + path.resolve(file), {waitUntil: 'domcontentloaded'});
            const r = await page.evaluate(() => window.hdrtoneView.ready);
            times[k].push(r.first_frame_ms);
            console.log(JSON.stringify({page: path.basename(file), run: i, ...r, wall_ms: Date.now() - t0, requests: requests.length,
                                        load: os.loadavg()[0]}));
            await page.close();
        }
    }
} finally {
    await browser.close();
}
const median = (a) => { const s = [...a].sort((x, y) => x - y); return s.length % 2 ? s[s.length >> 1] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2; };
for (const [k, file] of pages.entries()) console.log(`${path.basename(file)}: median first frame ${median(times[k]).toFixed(0)} ms over ${times[k].length} runs`);
