// SPDX-License-Identifier: MIT
// The viewer in a real browser: Debian's chromium (headless, SwiftShader) or, with
// --browser firefox, Debian's firefox-esr (WebDriver BiDi, a window on Xvfb, llvmpipe):
//   - for every live operator (firefox: a few, see firefoxOps), at its defaults and at one other
//     setting, a screenshot of the page at ui=0&zoom=1 equals `hdrtone OP IN OUT.png` within one
//     code value on >= 99.9 % of the samples, on crops of real images (mantiuk08, whose curve the
//     page solves, at three more settings on every image: `extra`);
//   - no request leaves the page (chromium: DevTools Network events, the document itself
//     excepted; firefox: BiDi network events, which report no file:// load, not even the
//     document, so a control page first shows that they see a request to a local server);
//   - the probe shows the file's values; the fragment round-trips the state.
// usage: node view_test.mjs --hdrtone BIN --work DIR --node-modules DIR --data DIR [--browser firefox]
// Exit 77 (CTest: skipped) when chromium is missing and cannot be installed, or, for firefox,
// when firefox-esr or Xvfb is not installed.
import {spawn, spawnSync} from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';

const arg = (name) => { const i = process.argv.indexOf('--' + name); return i > 0 ? process.argv[i + 1] : undefined; };
const hdrtone = arg('hdrtone'), work = arg('work'), nodeDir = arg('node-modules'), data = arg('data');
const firefox = arg('browser') === 'firefox';
fs.mkdirSync(work, {recursive: true});

// ---- setup: the browser from Debian, puppeteer-core from npm into the build folder ----------
const {findChromium, findFirefox, findXvfb, startXvfb, launch, launchFirefox, open} = await import('./browser.mjs');
let chromium = firefox ? undefined : findChromium();
if (firefox) {
    if (!findFirefox() || !findXvfb()) {
        console.log('SKIP: firefox-esr or Xvfb is not installed (apt-get install firefox-esr xvfb): ' +
                    'the viewer is not tested in Firefox');
        process.exit(77);
    }
} else if (!chromium && process.getuid && process.getuid() === 0) {
    console.log('installing chromium (apt-get install -y chromium)');
    spawnSync('apt-get', ['install', '-y', '-qq', 'chromium'], {stdio: 'inherit', env: {...process.env, DEBIAN_FRONTEND: 'noninteractive'}});
    chromium = findChromium();
}
if (!firefox && !chromium) {
    console.log('SKIP: chromium is not installed and cannot be installed here (apt-get install chromium)');
    process.exit(77);
}
if (!fs.existsSync(path.join(nodeDir, 'node_modules', 'puppeteer-core'))) {
    fs.mkdirSync(nodeDir, {recursive: true});
    const r = spawnSync('npm', ['install', '--prefix', nodeDir, '--no-audit', '--no-fund', 'puppeteer-core@26'], {stdio: 'inherit'});
    if (r.status !== 0) throw new Error('npm install puppeteer-core failed');
}

let failures = 0;
function check(ok, message) {
    if (!ok) { ++failures; console.log('FAIL ' + message); } else console.log('ok   ' + message);
}
// The CLI's results, two at a time, while the browser works on the ones already written.
const queue = [];
let running = 0;
function runAsync(args) {
    return new Promise((resolve, reject) => {
        queue.push(() => {
            ++running;
            const p = spawn(hdrtone, args, {stdio: ['ignore', 'ignore', 'pipe']});
            let err = '';
            p.stderr.on('data', (d) => { err += d; });
            p.on('close', (code) => {
                --running;
                if (queue.length) queue.shift()();
                code === 0 ? resolve() : reject(new Error('hdrtone ' + args.join(' ') + ': ' + err));
            });
        });
        if (running < 2) queue.shift()();
    });
}
function run(args) {
    const r = spawnSync(hdrtone, args, {encoding: 'utf8'});
    if (r.status !== 0) throw new Error('hdrtone ' + args.join(' ') + ': ' + r.stderr);
}

// One setting besides the defaults for every live operator: a parameter of its own, or the
// exposure and encoding for the ones without. A live operator missing here fails the test.
const other = {
    'clamp': 'ev=2', 'equalize': 'from-min=1&ev=-1', 'equalize-clamp': 'value=4', 'gamma': 'gamma=1.5',
    'clamp-gamma': 'value=8&gamma=2.6', 'reinhard02': 'key=0.36&white=inf&ev=1.5', 'drago03': 'bias=0.7&color=mantiuk09',
    'reinhard05': 'brightness=2&chromatic=0.5&light=0.7', 'aces': 'ev=1&encode=gamma:2.2', 'aces-hill': 'ev=-1&encode=linear',
    'hable': 'white=6', 'agx': 'look=punchy', 'pbr-neutral': 'ev=2', 'lottes': 'ev=-2&encode=gamma:1.8',
    'reinhard-extended': 'white=3&saturation=0.6', 'ferwerda96': 'display-max=300&ev=1',
    'pattanaik00': 'rod=0.1&ev=1', 'kimkautz08': 'c1=2&c2=0.8&ev=-1', 'mai11': 'ev=-1.5',
    'vanhateren06': 'pupil-area=50&color=mantiuk09', 'mantiuk08': 'display=lcd_bright&contrast=1.2&saturation=0.8',
};
// More settings, on every image: mantiuk08's curve is solved by the page (js/mantiuk08.js) from
// embedded statistics (EV 0) or from its own (another exposure, --pfstmo-statistics); the pixels
// per degree change the number of bands, the viewing geometry depends on the image's height.
const extra = {
    'mantiuk08': ['display=crt&ppd=60&white-y=2', 'ev=1.5&pfstmo-statistics=1&display-peak=300',
                  'viewing-distance=60&screen-height=30&scene-adaptation=100&ambient=1000'],
};
function cliArgs(fragment) {
    const out = [];
    for (const [k, v] of new URLSearchParams(fragment)) {
        const name = k === 'ev' ? 'exposure' : k;
        const flag = ['from-min', 'auto-key', 'pfstmo-statistics'].includes(k);
        if (v === '1' && flag) out.push('--' + name);
        else if (v !== '0' || !flag) out.push('--' + name, v);
    }
    return out;
}

// A real image cropped to 512 x 256 (hdrtone tile keeps the top-left corner of a larger image).
const sources = ['hdr/empty_warehouse_01_1k.hdr', 'exr/Desk.exr'];
const W = 512, H = 256;
// Firefox: the operators whose screenshots are compared (each kind of shader path: a global
// statistic, a plain curve, a 3D look, a colour appearance model, a curve solved by the page),
// to keep the test short.
const firefoxOps = ['reinhard02', 'clamp-gamma', 'agx', 'mai11', 'mantiuk08'];
const t0 = Date.now();
const xvfb = firefox ? await startXvfb(findXvfb()) : undefined;
let browser;
try {
    browser = firefox ? await launchFirefox(path.join(nodeDir, 'node_modules'), findFirefox(), xvfb.display)
                      : await launch(path.join(nodeDir, 'node_modules'), chromium);
} catch (e) {
    if (xvfb) xvfb.stop();
    throw e;
}
console.log('browser: ' + await browser.version() + ' (' + ((Date.now() - t0) / 1000).toFixed(1) + ' s to launch)');
// Only the document: chromium reports it (and so shows that its instrumentation is live);
// firefox reports no file:// load, and its control page below shows that it sees the others.
const onlyDocument = (requests) => (firefox ? requests.length === 0 : requests.length === 1 && requests[0].startsWith('file://'));
const compare = await browser.newPage();
// Decodes a screenshot and a PNG of the CLI in the browser (no PNG code of our own) and
// compares them sample by sample.
async function sameAsPng(shot, png) {
    return compare.evaluate(async (a, b) => {
        const pixels = async (b64) => {
            const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
            const bmp = await createImageBitmap(new Blob([bytes], {type: 'image/png'}), {colorSpaceConversion: 'none', premultiplyAlpha: 'none'});
            const c = new OffscreenCanvas(bmp.width, bmp.height);
            const g = c.getContext('2d', {colorSpace: 'srgb'});
            g.drawImage(bmp, 0, 0);
            return {w: bmp.width, h: bmp.height, d: g.getImageData(0, 0, bmp.width, bmp.height).data};
        };
        const A = await pixels(a), B = await pixels(b);
        if (A.w !== B.w || A.h !== B.h) return {size: [A.w, A.h, B.w, B.h]};
        let within = 0, total = 0, max = 0, worst = null;
        for (let i = 0; i < A.d.length; ++i) {
            if (i % 4 === 3) continue;
            const d = Math.abs(A.d[i] - B.d[i]);
            ++total;
            if (d <= 1) ++within;
            if (d > max) { max = d; worst = {x: (i >> 2) % A.w, y: Math.floor((i >> 2) / A.w), c: i % 4, page: A.d[i], cli: B.d[i]}; }
        }
        return {fraction: within / total, max, worst};
    }, shot, fs.readFileSync(png).toString('base64'));
}
async function screenshotAt(page, hash) {
    await page.evaluate((h) => { location.hash = h; return new Promise((r) => setTimeout(r, 0)); }, hash);
    await page.evaluate(() => window.hdrtoneView.render());
    // (BiDi has no optimizeForSpeed)
    return page.screenshot({clip: {x: 0, y: 0, width: W, height: H}, encoding: 'base64', captureBeyondViewport: false,
                            ...(firefox ? {} : {optimizeForSpeed: true})});
}
try {
    if (firefox) {
        // The control: BiDi's events see a page's requests to a server on this machine.
        let hits = 0;
        const server = http.createServer((q, r) => { ++hits; r.end(''); });
        await new Promise((r) => server.listen(0, '127.0.0.1', r));
        const control = path.join(work, 'control.html');
        const origin = 'http://127.0.0.1:' + server.address().port;
        fs.writeFileSync(control, `<!doctype html><img src="${origin}/a.png"><script>window.hdrtoneView = {ready: ` +
                         `fetch('${origin}/b', {mode: 'no-cors'}).then(() => 0, () => 0)};</script>`);
        const c = await open(browser, 'file://' + control, W, H);
        await c.page.close();
        server.close();
        check(c.requests.length === 2 && hits === 2, 'control page: BiDi network events see ' + JSON.stringify(c.requests) +
              ' (the server saw ' + hits + ' of 2 requests)');
    }
    for (const [index, source] of sources.entries()) {
        const crop = path.join(work, 'crop' + index + '.pfm');
        run(['tile', path.join(data, source), crop, '--width', String(W), '--height', String(H)]);
        const html = path.join(work, 'view' + index + '.html');
        run(['view', crop, html, '--title', source]);
        const config = JSON.parse(/<script type="application\/json" id="hdrtone-config">(.*?)<\/script>/s.exec(fs.readFileSync(html, 'utf8'))[1]);
        const allLive = config.operators.filter((o) => o.live).map((o) => o.name);
        const live = firefox ? allLive.filter((o) => firefoxOps.includes(o)) : allLive;
        if (firefox && index === 0) check(live.length === firefoxOps.length, 'live: ' + live.join(' '));
        if (!firefox && index === 0) {
            check(live.length >= 10, live.length + ' live operators: ' + live.join(' '));
            for (const o of live) check(other[o] !== undefined, o + ' has a non-default setting in the test');
        }
        // The first image at the defaults and the other setting, the others at the defaults; the
        // extra settings on every image (firefox: not).
        const settings = (op) => [...(index === 0 ? ['', other[op] || ''] : ['']), ...(firefox ? [] : extra[op] || [])];
        const pngName = (op, j) => path.join(work, `cli-${index}-${op}-${j === 0 ? 0 : j === 1 && index === 0 ? 1 : 'extra' + j}.png`);
        const pngs = {};
        for (const op of live) {
            for (const [j, setting] of settings(op).entries()) {
                const png = pngName(op, j);
                pngs[png] = runAsync([op, crop, png, ...cliArgs(setting)]);
            }
        }
        const {page, requests, errors} = await open(browser, 'file://' + html, W, H);
        for (const op of live) {
            for (const [j, setting] of settings(op).entries()) {
                const png = pngName(op, j);
                await pngs[png];
                const hash = '#op=' + op + (setting ? '&' + setting : '') + '&ui=0&zoom=1&x=0&y=0';
                const shot = await screenshotAt(page, hash);
                const r = await sameAsPng(shot, png);
                const label = `${source} ${op} ${setting || 'defaults'}`;
                if (r.size) check(false, label + ': sizes differ ' + r.size);
                else check(r.fraction >= 0.999, `${label}: ${(100 * r.fraction).toFixed(3)} % within 1 code value, max ${r.max}` +
                           (r.max > 1 ? ' at ' + JSON.stringify(r.worst) : ''));
            }
        }
        if (index === 0) {
            // The probe shows the file's values (as embedded: half floats, relative error <= 2^-11).
            const pfm = fs.readFileSync(crop);
            let header = 0;
            for (let lines = 0; lines < 3; ++header) if (pfm[header] === 10) ++lines;
            const file = (x, y, c) => pfm.readFloatLE(header + 12 * ((H - 1 - y) * W + x) + 4 * c);  // PFM rows bottom-up
            for (const [x, y] of [[0, 0], [100, 50], [W - 1, H - 1], [300, 20]]) {
                const p = await page.evaluate((x, y) => window.hdrtoneView.probe(x, y), x, y);
                const ok = [0, 1, 2].every((c) => Math.abs(p.rgb[c] - file(x, y, c)) <= Math.abs(file(x, y, c)) * 2 ** -11 + 1e-7);
                check(ok, `probe (${x}, ${y}): ${p.rgb.map((v) => v.toPrecision(5))} vs file ${[0, 1, 2].map((c) => file(x, y, c).toPrecision(5))}, code ${p.code}`);
            }
            // The fragment round-trips: a state set by URL is written back with the same values.
            const state = '#op=drago03&bias=0.7&saturation=0.8&color=mantiuk09&ev=1.5&encode=gamma%3A2.2&zoom=2&x=10&y=5&ui=0';
            await page.evaluate((h) => { location.hash = h; return new Promise((r) => setTimeout(r, 0)); }, state);
            const back = await page.evaluate(() => { window.hdrtoneView.render(); return location.hash; });
            const a = new URLSearchParams(state.slice(1)), b = new URLSearchParams(back.slice(1));
            check([...a].every(([k, v]) => b.get(k) === v), 'fragment round trip: ' + back);
            // reinhard02's parameters of --local only (phi, epsilon, scales: ParamSpec::local_only)
            // are neither controls nor in the fragment; its global ones are.
            await page.evaluate(() => { location.hash = '#op=reinhard02&ui=1'; return new Promise((r) => setTimeout(r, 0)); });
            const controls = await page.evaluate(() => {
                window.hdrtoneView.render();
                return {text: document.getElementById('params').textContent, hash: location.hash};
            });
            check(controls.text.includes('key') && controls.text.includes('white') &&
                  !['phi', 'epsilon', 'scales'].some((n) => controls.text.includes(n) || controls.hash.includes(n + '=')),
                  'reinhard02 shows no --local-only parameter: ' + controls.text + ' ' + controls.hash);
            const reload = await open(browser, 'file://' + html + back, W, H);
            const again = await reload.page.evaluate(() => location.hash);
            check(again === back, 'the fragment reproduces the view after a reload: ' + again);
            await reload.page.close();
            check(onlyDocument(reload.requests), 'reloaded page: no request besides the document ' + JSON.stringify(reload.requests));
            // mantiuk08 with a display the CLI refuses says so, as the CLI does.
            if (live.includes('mantiuk08')) {
                await page.evaluate(() => { location.hash = '#op=mantiuk08&display-black=300&ui=0'; return new Promise((r) => setTimeout(r, 0)); });
                const shown = await page.evaluate(() => { window.hdrtoneView.render(); return document.getElementById('error').textContent; });
                check(shown.includes('must be below its peak'), 'mantiuk08 with black above peak: ' + shown);
                await page.evaluate(() => { location.hash = '#op=mantiuk08&viewing-distance=60&ui=0'; return new Promise((r) => setTimeout(r, 0)); });
                const alone = await page.evaluate(() => { window.hdrtoneView.render(); return document.getElementById('error').textContent; });
                check(alone.includes('go together'), 'mantiuk08 with --viewing-distance alone: ' + alone);
            }
        }
        check(errors.length === 0, source + ': no script error ' + errors.join(' | '));
        check(onlyDocument(requests), source + ': requests seen by ' + (firefox ? 'BiDi' : 'DevTools') + ': ' + JSON.stringify(requests) +
              ' (only the document itself is allowed)');
        await page.close();
    }
    // Tiling: with textures limited to 200 pixels the image is drawn from 3 x 2 textures.
    {
        const t = await open(browser, 'file://' + path.join(work, 'view0.html') + '?max-texture=200', W, H);
        const second = firefox ? 'agx' : 'drago03';
        for (const [op, setting] of [['reinhard02', ''], [second, other[second]]]) {
            const png = path.join(work, `cli-0-${op}-${setting ? 1 : 0}.png`);
            const r = await sameAsPng(await screenshotAt(t.page, '#op=' + op + (setting ? '&' + setting : '') + '&ui=0&zoom=1&x=0&y=0'), png);
            check(r.fraction >= 0.999, `tiled (textures of 200 pixels) ${op}: ${(100 * r.fraction).toFixed(3)} % within 1 code value, max ${r.max}`);
        }
        const tiles = await t.page.evaluate(() => window.hdrtoneView.tiles());
        check(tiles === 6, 'tiled into ' + tiles + ' textures');
        await t.page.close();
    }

    // --bake: a local operator rendered by hdrtone at view time is shown exactly.
    const bakedPage = path.join(work, 'baked.html');
    run(['view', path.join(work, 'crop0.pfm'), bakedPage, '--bake', 'durand02,ashikhmin02']);
    for (const op of ['durand02', 'ashikhmin02']) {
        const png = path.join(work, 'cli-baked-' + op + '.png');
        run([op, path.join(work, 'crop0.pfm'), png]);
        const b = await open(browser, 'file://' + bakedPage, W, H);
        const r = await sameAsPng(await screenshotAt(b.page, '#op=' + op + '&ui=0&zoom=1&x=0&y=0'), png);
        check(r.fraction === 1 && r.max === 0, `--bake ${op}: ${(100 * r.fraction).toFixed(3)} % equal to the CLI's PNG, max ${r.max}`);
        check(onlyDocument(b.requests) && b.errors.length === 0, `--bake page: no request, no error ${b.errors.join(' | ')}`);
        await b.page.close();
    }

    // --compare: the B side shows IN2 with the same settings (here aces, in firefox reinhard02,
    // on the second crop).
    const abOp = firefox ? 'reinhard02' : 'aces', notOp = firefox ? 'clamp-gamma' : 'clamp';
    const ab = path.join(work, 'compare.html');
    run(['view', path.join(work, 'crop0.pfm'), ab, '--compare', path.join(work, 'crop1.pfm')]);
    const {page, requests} = await open(browser, 'file://' + ab, W, H);
    for (const [side, png] of [['b', `cli-1-${abOp}-0.png`], ['a', `cli-0-${abOp}-0.png`]]) {
        const r = await sameAsPng(await screenshotAt(page, '#op=' + abOp + '&ab=image&side=' + side + '&ui=0&zoom=1&x=0&y=0'), path.join(work, png));
        check(r.fraction >= 0.999, `--compare, side ${side}: ${(100 * r.fraction).toFixed(3)} % within 1 code value of ${png}`);
    }
    // The comparison itself tells operators apart: aces is not clamp (reinhard02 not clamp-gamma).
    const wrong = await sameAsPng(await screenshotAt(page, '#op=' + abOp + '&ui=0&zoom=1&x=0&y=0'), path.join(work, `cli-0-${notOp}-0.png`));
    check(wrong.fraction < 0.99, `the pixel comparison sees ${abOp} differ from ${notOp} (${(100 * wrong.fraction).toFixed(1)} % within 1)`);
    check(onlyDocument(requests), '--compare page: no request besides the document');
    await page.close();
} finally {
    await browser.close();
    if (xvfb) xvfb.stop();
}
console.log(`${failures} failure(s), ${((Date.now() - t0) / 1000).toFixed(1)} s`);
process.exit(failures ? 1 : 0);
