// SPDX-License-Identifier: MIT
// mantiuk08 in the viewer page: for each setting, the time the page takes to get the statistics
// (embedded at EV 0, counted by the page otherwise) and to solve the tone curve (js/mantiuk08.js),
// as the page measures them, and the whole frame as node sees it, in headless chromium. Each
// setting is shown twice in a row: the second time only draws (the curve is cached). Prints one
// JSON line per setting with the load average.
//   node bench/view_mantiuk08.mjs PAGE.html NODE_MODULES_DIR [SETTING ...]
import os from 'node:os';
import path from 'node:path';
import {findChromium, launch, open} from '../tests/view/browser.mjs';

const [html, nodeModules, ...given] = process.argv.slice(2);
const settings = given.length ? given : ['', 'contrast=1.2', 'display=lcd_bright&saturation=0.8', 'display=crt&ppd=60&white-y=2',
                                         'display-peak=300&ambient=1000', 'ev=1', 'pfstmo-statistics=1'];
const browser = await launch(nodeModules, findChromium());
try {
    const {page} = await open(browser, 'file://' + path.resolve(html), 1600, 900);
    for (const setting of settings) {
        const times = [];
        for (let k = 0; k < 2; ++k) {
            const t0 = Date.now();
            await page.evaluate((h) => { location.hash = h; return new Promise((r) => setTimeout(r, 0)); }, '#op=mantiuk08&' + setting);
            await page.evaluate(() => window.hdrtoneView.render());
            times.push(Date.now() - t0);
        }
        const t = await page.evaluate(() => window.hdrtoneView.mantiuk08Timing());
        console.log(JSON.stringify({setting: setting || 'defaults', ...t, frame_ms: times[0], cached_frame_ms: times[1], load: os.loadavg()[0]}));
    }
} finally {
    await browser.close();
}
