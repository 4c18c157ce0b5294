// SPDX-License-Identifier: MIT
// Launching the browsers of the viewer's tests and benchmark, with every request of a page
// recorded through the browser's own instrumentation:
//   - Debian's chromium, headless, software WebGL (SwiftShader); requests from the DevTools
//     protocol's Network events;
//   - Debian's firefox-esr through WebDriver BiDi, on a virtual X server (Xvfb) with Mesa's
//     llvmpipe: headless Firefox has no WebGL on Linux ("Exhausted GL driver options"), a
//     window on Xvfb has WebGL2; requests from BiDi's network events.
import {createRequire} from 'node:module';
import {spawn} from 'node:child_process';
import fs from 'node:fs';

export const chromiumPaths = ['/usr/bin/chromium', '/usr/bin/chromium-browser', '/usr/bin/google-chrome'];
export function findChromium() { return chromiumPaths.find((p) => fs.existsSync(p)); }
export const firefoxPaths = ['/usr/bin/firefox-esr', '/usr/bin/firefox'];
export function findFirefox() { return firefoxPaths.find((p) => fs.existsSync(p)); }
export const xvfbPaths = ['/usr/bin/Xvfb'];
export function findXvfb() { return xvfbPaths.find((p) => fs.existsSync(p)); }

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

// Starts Xvfb on a free display (it writes the display's number to fd 3); resolves to
// {display, stop}. stop() ends that Xvfb (by its own pid) and nothing else.
export function startXvfb(xvfb) {
    return new Promise((resolve, reject) => {
        const p = spawn(xvfb, ['-displayfd', '3', '-screen', '0', '1280x1024x24', '-nolisten', 'tcp'],
                        {stdio: ['ignore', 'ignore', 'pipe', 'pipe']});
        let out = '', err = '';
        p.stderr.on('data', (d) => { err += d; });
        p.stdio[3].on('data', (d) => {
            out += d;
            if (out.includes('\n')) resolve({display: ':' + out.trim(), stop: () => p.kill('SIGTERM')});
        });
        p.on('exit', (code) => reject(new Error('Xvfb exited (' + code + '): ' + err)));
    });
}

// Firefox in a window on the X display `display` (from startXvfb), software GL (llvmpipe).
export async function launchFirefox(nodeModules, executablePath, display) {
    const require = createRequire(nodeModules + '/');
    const puppeteer = require('puppeteer-core');
    const env = {...process.env, DISPLAY: display, LIBGL_ALWAYS_SOFTWARE: '1'};
    delete env.MOZ_HEADLESS;
    return puppeteer.launch({
        browser: 'firefox',
        executablePath,
        headless: false,
        env,
        extraPrefsFirefox: {
            'webgl.force-enabled': true,
            'gfx.color_management.mode': 0,  // no colour management of the page or the PNGs compared
            'browser.startup.homepage_override.mstone': 'ignore',
        },
    });
}

// Opens `url` in a new page of `browser` at the given viewport; returns the page, the list of
// every request the page made (chromium: the document itself included; firefox: BiDi reports no
// event for a file:// document) and the script errors.
export async function open(browser, url, width, height) {
    const page = await browser.newPage();
    await page.setViewport({width, height, deviceScaleFactor: 1});
    const requests = [];
    if ((await browser.version()).toLowerCase().startsWith('firefox')) {
        page.on('request', (r) => requests.push(r.url()));
    } else {
        const cdp = await page.createCDPSession();
        await cdp.send('Network.enable');
        cdp.on('Network.requestWillBeSent', (e) => requests.push(e.request.url));
    }
    const errors = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    await page.goto(url, {waitUntil: 'load'});
    await page.evaluate(() => window.hdrtoneView.ready);
    return {page, requests, errors};
}
