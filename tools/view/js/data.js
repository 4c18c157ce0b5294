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

// Milliseconds from navigation at each step of the start (the first time it is reached), for
// bench/view_first_frame.mjs.
const marks = {};
const mark = (name) => { if (!(name in marks)) marks[name] = performance.now(); };

// ---- data: base64 -> zlib -> bands of rows: high bytes then low bytes of every half float ---
// Every zlib stream of the page comes in chunks of base64, each followed by a call of
// hdrtoneFeed (tools/cli/view.cpp): the chunk is decoded and written to the stream's inflater
// at once, so inflating, un-shuffling and uploading overlap with the parser reading the next
// chunks.
const streams = {};
function stream(id) {
    if (!streams[id]) {
        const ds = new DecompressionStream('deflate');
        streams[id] = {writer: ds.writable.getWriter(), readable: ds.readable};
    }
    return streams[id];
}
function base64Bytes(text) {
    if (Uint8Array.fromBase64) return Uint8Array.fromBase64(text);
    const bin = atob(text), bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return bytes;
}
window.hdrtoneFeed = (id, last) => {
    const chunk = document.currentScript.previousElementSibling;
    const s = stream(id);
    s.writer.write(base64Bytes(chunk.textContent));
    chunk.remove();  // the text is no longer needed
    if (last) {
        s.writer.close();
        mark('fed_ms');
    }
};
// A whole stream's bytes (the baked results).
const inflate = async (id) => new Uint8Array(await new Response(stream(id).readable).arrayBuffer());
// n samples of one band: raw[at, at + n) high bytes, raw[at + n, at + 2n) low bytes, into
// out[to, to + n).
function unshuffle(raw, at, n, out, to) {
    let i = 0;
    if (littleEndian && at % 4 === 0 && n % 4 === 0 && to % 2 === 0) {
        // Four samples a step: a 32-bit word of high bytes and one of low bytes make two words
        // of two halves each.
        const hi = new Uint32Array(raw.buffer, raw.byteOffset + at, n / 4), lo = new Uint32Array(raw.buffer, raw.byteOffset + at + n, n / 4);
        const words = new Uint32Array(out.buffer, out.byteOffset + 2 * to, n / 2);
        for (let j = 0; j < n / 4; ++j) {
            const h = hi[j], l = lo[j];
            words[2 * j] = (l & 0xff) | ((l & 0xff00) << 8) | ((h & 0xff) << 8) | ((h & 0xff00) << 16);
            words[2 * j + 1] = ((l >>> 16) & 0xff) | ((l >>> 8) & 0xff0000) | ((h >>> 8) & 0xff00) | (h & 0xff000000);
        }
        i = n;
    }
    for (; i < n; ++i) out[to + i] = (raw[at + i] << 8) | raw[at + n + i];
}
// Image `index`: read as it is inflated; every complete band of rows becomes half floats and is
// uploaded to its tiles at once. Returns the half floats (the probe and the statistics read
// them) and the tiles.
async function decodeImage(index) {
    const band = config.images[index].band_rows, row = 3 * W;
    const halves = new Uint16Array(row * H), raw = new Uint8Array(2 * row * H);
    const tiles = allocateTiles(gl.RGB16F);
    const reader = stream('hdrtone-data-' + index).readable.getReader();
    let filled = 0, y0 = 0;
    for (;;) {
        const {done, value} = await reader.read();
        if (done) break;
        if (filled + value.length > raw.length) throw new Error('the embedded data is longer than the image');
        raw.set(value, filled);
        filled += value.length;
        for (let rows; y0 < H && filled >= 2 * row * (y0 + (rows = Math.min(band, H - y0))); y0 += rows) {
            unshuffle(raw, 2 * row * y0, row * rows, halves, row * y0);
            uploadRows(tiles, halves, y0, rows, gl.HALF_FLOAT);
        }
    }
    if (y0 < H) throw new Error('the embedded data is shorter than the image');
    return {halves, tiles};
}
const littleEndian = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;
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
