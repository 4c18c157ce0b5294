// SPDX-License-Identifier: MIT
// Launching Debian's chromium headless with software WebGL (SwiftShader) for the viewer's tests
// and benchmark, with every request of a page recorded through the DevTools protocol.
import {createRequire} from 'node:module';
import fs from 'node:fs';

export const chromiumPaths = ['/usr/bin/chromium', '/usr/bin/chromium-browser', '/usr/bin/google-chrome'];
export function findChromium() { return chromiumPaths.find((p) => fs.existsSync(p)); }

export async function launch(nodeModules, executablePath) {
    const require = createRequire(nodeModules + '/');
    const puppeteer = require('puppeteer-core');
    return puppeteer.launch({
        executablePath,
        headless: true,
        args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist',
               '--force-color-profile=srgb', '--no-sandbox',
               '--disable-background-networking', '--disable-component-update', '--no-first-run'],
    });
}

// Opens `url` in a new page of `browser` at the given viewport; returns the page and the list
// of every request the page made after the document itself (DevTools Network events).
export async function open(browser, url, width, height) {
    const page = await browser.newPage();
    await page.setViewport({width, height, deviceScaleFactor: 1});
    const requests = [];
    const cdp = await page.createCDPSession();
    await cdp.send('Network.enable');
    cdp.on('Network.requestWillBeSent', (e) => requests.push(e.request.url));
    const errors = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    await page.goto(url, {waitUntil: 'load'});
    await page.evaluate(() => window.hdrtoneView.ready);
    return {page, requests, errors};
}
