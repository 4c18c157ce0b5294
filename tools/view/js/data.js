// SPDX-License-Identifier: MIT
// The page of `hdrtone view`, part 1 of the scripts tools/view/embed.cmake joins in order (the
// list is in tools/CMakeLists.txt) inside one function: the configuration written by
// tools/cli/view.cpp and the embedded half floats. No network: everything is in the page.
const config = JSON.parse(document.getElementById('hdrtone-config').textContent);
const W = config.width, H = config.height;
const $ = (id) => document.getElementById(id);
const f32 = Math.fround;
const ops = config.operators;
const liveOps = ops.filter((o) => o.live);
const opByName = Object.fromEntries(ops.map((o) => [o.name, o]));
// Operators rendered by hdrtone at view time (--bake), shown as they are: no parameters.
const baked = new Set(config.baked);
const shown = (name) => (opByName[name] && opByName[name].live) || baked.has(name);

// ---- data: base64 -> zlib -> high bytes then low bytes of every half float ------------------
async function inflate(id) {
    const text = $(id).textContent;
    let bytes;
    if (Uint8Array.fromBase64) bytes = Uint8Array.fromBase64(text);
    else {
        const bin = atob(text);
        bytes = new Uint8Array(bin.length);
        for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    }
    // The whole input written at once (measured 40 % faster than piping a Blob's stream).
    const ds = new DecompressionStream('deflate');
    const writer = ds.writable.getWriter();
    writer.write(bytes);
    writer.close();
    return new Uint8Array(await new Response(ds.readable).arrayBuffer());
}
async function decodeImage(index) {
    const raw = await inflate('hdrtone-data-' + index);
    const n = raw.length / 2;
    const halves = new Uint16Array(n);
    for (let i = 0; i < n; ++i) halves[i] = (raw[i] << 8) | raw[n + i];
    return halves;
}
let halfTable = null;
function halfToFloat(h) {
    const s = h & 0x8000 ? -1 : 1, e = (h >> 10) & 31, m = h & 1023;
    if (e === 0) return s * m * 2 ** -24;
    if (e === 31) return m ? NaN : s * Infinity;
    return s * (1 + m / 1024) * 2 ** (e - 15);
}
function floats(img) {
    if (!img.floats) {
        if (!halfTable) {
            halfTable = new Float32Array(65536);
            for (let h = 0; h < 65536; ++h) halfTable[h] = halfToFloat(h);
        }
        img.floats = new Float32Array(img.halves.length);
        for (let i = 0; i < img.halves.length; ++i) img.floats[i] = halfTable[img.halves[i]];
    }
    return img.floats;
}
const lum = (r, g, b) => f32(f32(f32(0.2126 * r) + f32(0.7152 * g)) + f32(0.0722 * b));
