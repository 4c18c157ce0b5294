// SPDX-License-Identifier: MIT
// The page of `hdrtone view`: decodes the embedded half floats, runs the operator chosen in
// the registry table (written by tools/cli/view.cpp) as a WebGL2 shader, and keeps the whole
// state in the URL fragment. No network: everything it reads is in this file.
'use strict';
(() => {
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

// ---- statistics at an exposure: embedded at EV 0, scaled or recomputed for others ----------
function logStats(img, op, scale) {
    const base = img.stats.log[op];
    if (scale === 1) return base;
    const key = op + ':' + scale;
    img.cache = img.cache || {};
    if (img.cache[key]) return img.cache[key];
    const v = floats(img), n = W * H;
    let sum = 0, max = 0, minPos = Infinity, mean = 0;
    for (let i = 0; i < n; ++i) {
        const l = lum(f32(v[3 * i] * scale), f32(v[3 * i + 1] * scale), f32(v[3 * i + 2] * scale));
        sum += Math.log(base.delta + l);
        mean += l;
        if (l > max) max = l;
        if (l > 0 && l < minPos) minPos = l;
    }
    const r = {delta: base.delta, log_average: Math.exp(sum / n), max, min_positive: minPos === Infinity ? 0 : minPos, mean: mean / n};
    img.cache[key] = r;
    return r;
}
function invWhite2(white) { return !isFinite(white) || !(white > 0) ? 0 : f32(1 / f32(white * white)); }

// Per operator: the uniforms its shader needs besides p_<param>, as its C++ source computes
// them (double where it uses double, float where it rounds to float).
const derive = {
    'equalize': (p, img, s) => ({u_hi: f32(img.stats.max_value * s), u_lo: p['from-min'] ? f32(img.stats.min_value * s) : 0}),
    'gamma': (p, img, s) => ({u_hi: f32(img.stats.max_value * s), u_inv_g: f32(1 / f32(p.gamma))}),
    'clamp-gamma': (p) => ({u_inv_g: f32(1 / f32(p.gamma))}),
    'reinhard02': (p, img, s) => {
        const st = logStats(img, 'reinhard02', s);
        let key = f32(p.key);
        if (p['auto-key']) key = s === 1 ? img.stats.log.reinhard02_auto_key : autoKey(img, st.log_average, s);
        const scale = f32(key / st.log_average);
        const white = p.white !== null ? f32(p.white) : f32(scale * st.max);
        return {u_scale_l: scale, u_inv_white2: invWhite2(white)};
    },
    'drago03': (p, img, s) => {
        const st = logStats(img, 'drago03', s);
        if (!(st.max > 0)) return {u_black: 1};
        const invAvg = 1 / st.log_average, lMax = st.max * invAvg;
        return {u_black: 0, u_inv_avg: invAvg, u_l_max: lMax, u_norm: 1 / Math.log10(lMax + 1),
                u_bias_p: Math.log(f32(p.bias)) / Math.log(0.5)};
    },
    'reinhard05': (p, img, s) => reinhard05Uniforms(p, img, s),
    'lottes': () => {
        const a = f32(1.6), ad = a * f32(0.977), hdr = f32(8), mi = f32(0.18), mo = f32(0.267);
        const mia = mi ** a, miad = mi ** ad, ha = hdr ** a, had = hdr ** ad;
        const denom = (had - miad) * mo;
        return {u_a: a, u_ad: ad, u_b: (-mia + ha * mo) / denom, u_c: (had * mia - ha * miad * mo) / denom};
    },
    'reinhard-extended': (p, img, s) => ({u_inv_white2: invWhite2(p.white !== null ? f32(p.white) : f32(img.stats.max_luminance * s))}),
};
// reinhard02_estimate_key (JGT eq. 6) from the 1st and 99th percentiles, which scale exactly.
function autoKey(img, logAverage, s) {
    const lo = Math.log2(img.stats.p01 * s), hi = Math.log2(img.stats.p99 * s);
    if (!(img.stats.p99 > 0) || !(logAverage > 0) || !(hi > lo)) return f32(0.18);
    return f32(0.18 * 4 ** ((2 * Math.log2(logAverage) - lo - hi) / (hi - lo)));
}
function reinhard05Uniforms(p, img, s) {
    const st = logStats(img, 'reinhard05', s);
    let m = p.contrast !== null ? f32(p.contrast) : 0.3;
    if (p.contrast === null && st.max > 0 && st.min_positive < st.max) {
        const lnMax = Math.log(st.max), lnMin = Math.log(st.min_positive);
        const k = Math.min(1, Math.max(0, (lnMax - Math.log(st.log_average)) / (lnMax - lnMin)));
        m = 0.3 + 0.7 * k ** 1.4;
    }
    const f = Math.exp(-f32(p.brightness)), c = f32(p.chromatic), l = f32(p.light), mf = f32(m);
    const global = img.stats.channel_mean.map((cav) => c * cav * s + (1 - c) * st.mean);
    const key = [s, f, c, l, mf].join(',');
    img.r05 = img.r05 || {};
    if (!img.r05[key]) {
        // The smallest and largest response over the image, to normalise by (in C++ after the pass).
        const v = floats(img), n = W * H;
        let lo = Infinity, hi = -Infinity;
        for (let i = 0; i < n; ++i) {
            const r = f32(v[3 * i] * s), g = f32(v[3 * i + 1] * s), b = f32(v[3 * i + 2] * s);
            const lx = lum(r, g, b);
            const px = [r, g, b];
            for (let ch = 0; ch < 3; ++ch) {
                const col = px[ch];
                const adapted = f32(f32(f * (l * (c * col + (1 - c) * lx) + (1 - l) * global[ch])) ** mf);
                const rf = col > 0 ? f32(col / (col + adapted)) : 0;
                if (rf < lo) lo = rf;
                if (rf > hi) hi = rf;
            }
        }
        img.r05[key] = {lo, hi};
    }
    const {lo, hi} = img.r05[key];
    return {u_f: f, u_m: mf, u_global: global, u_lo: lo, u_inv: hi > lo ? f32(1 / f32(hi - lo)) : 1, u_normalise: hi > lo ? 1 : 0};
}

// ---- state and the URL fragment -----------------------------------------------------------
function defaults(op) {
    const p = {};
    for (const s of op.params) {
        if (s.type === 'flag') p[s.name] = false;
        else if (s.type === 'choice' || s.type === 'text') p[s.name] = s.default_choice;
        else p[s.name] = s.auto ? null : s.default;
    }
    return p;
}
// A value of `spec` from its text, checked like the CLI's set_param; throws with the range.
function parseValue(spec, text) {
    if (spec.type === 'flag') {
        if (text === '1' || text === 'true' || text === '') return true;
        if (text === '0' || text === 'false') return false;
        throw new Error('--' + spec.name + ' is a switch (0 or 1)');
    }
    if (spec.type === 'choice') {
        if (!spec.choices.includes(text)) throw new Error('--' + spec.name + ' expects ' + spec.range);
        return text;
    }
    if (spec.type === 'text') {
        if (spec.name === 'encode' && !/^(srgb|linear|gamma:([0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?))$/.test(text)) throw new Error('--encode expects srgb|gamma:G|linear');
        if (spec.name === 'encode' && text.startsWith('gamma:') && !(Number(text.slice(6)) > 0)) throw new Error('--encode gamma:G needs G > 0');
        return text;
    }
    if (text === 'auto' && spec.auto) return null;
    const v = text === 'inf' && spec.allow_infinity ? Infinity : Number(text);
    if (text.trim() === '' || Number.isNaN(v)) throw new Error('--' + spec.name + ' expects a number, got "' + text + '"');
    if (!(v === Infinity && spec.allow_infinity)) {
        const min = spec.min === null ? -Infinity : spec.min, max = spec.max === null ? Infinity : spec.max;
        const low = spec.min_exclusive ? v <= min : v < min, high = spec.max_exclusive ? v >= max : v > max;
        if (low || high || !isFinite(v)) throw new Error('--' + spec.name + ' out of range ' + spec.range + ': ' + text);
        if (spec.type === 'integer' && !Number.isInteger(v)) throw new Error('--' + spec.name + ' expects an integer');
    }
    return v;
}
function valueText(spec, v) {
    if (spec.type === 'flag') return v ? '1' : '0';
    if (v === null) return 'auto';
    if (v === Infinity) return 'inf';
    return String(v);
}
const state = {op: liveOps.find((o) => o.name === 'reinhard02') ? 'reinhard02' : (liveOps[0] || {}).name, params: {},
               zoom: 1, x: 0, y: 0, ui: 1, fit: true, mode: 'tone', ab: 'off', split: 0.5, side: 'split'};
const messages = [];
function applyFragment() {
    const q = new URLSearchParams(location.hash.slice(1));
    messages.length = 0;
    if (q.has('op')) {
        const o = opByName[q.get('op')];
        if (o && shown(o.name)) state.op = o.name;
        else messages.push(o ? q.get('op') + ' is not live: ' + o.baked_only + ' (hdrtone view --bake ' + o.name + ')' : 'unknown operator ' + q.get('op'));
    }
    const op = opByName[state.op];
    state.params = defaults(op);
    if (baked.has(op.name) && !op.live) {  // at its defaults, EV 0: the parameters are fixed
        messages.push(op.name + ': rendered by hdrtone at its defaults (--bake); parameters and exposure are fixed');
        state.params.exposure = 0;
    }
    for (const s of op.params) {
        const key = s.name === 'exposure' ? 'ev' : s.name;
        if (!q.has(key) || (baked.has(op.name) && !op.live)) continue;
        try { state.params[s.name] = parseValue(s, q.get(key)); } catch (e) { messages.push(e.message); }
    }
    if (op.local_switch && state.params[op.local_switch]) {
        messages.push('--' + op.local_switch + ' makes ' + op.name + ' local: not live (the global operator is shown)');
        state.params[op.local_switch] = false;
    }
    const num = (k, d) => (q.has(k) && isFinite(Number(q.get(k))) ? Number(q.get(k)) : d);
    state.ui = num('ui', 1) ? 1 : 0;
    state.fit = !q.has('zoom') && state.ui === 1;
    state.zoom = Math.max(1 / 64, Math.min(256, num('zoom', 1)));
    state.x = num('x', 0);
    state.y = num('y', 0);
    state.mode = ['tone', 'false', 'clip'].includes(q.get('mode')) ? q.get('mode') : 'tone';
    state.ab = q.get('ab') || 'off';
    state.split = Math.max(0, Math.min(1, num('split', 0.5)));
    state.side = ['split', 'a', 'b'].includes(q.get('side')) ? q.get('side') : 'split';
}
function fragment() {
    const op = opByName[state.op];
    const parts = ['op=' + state.op];
    for (const s of isBaked(state.op) ? [] : op.params) {
        if (op.local_switch === s.name) continue;
        parts.push((s.name === 'exposure' ? 'ev' : s.name) + '=' + encodeURIComponent(valueText(s, state.params[s.name])));
    }
    parts.push('zoom=' + +state.zoom.toPrecision(6), 'x=' + +state.x.toFixed(2), 'y=' + +state.y.toFixed(2), 'ui=' + state.ui);
    if (state.mode !== 'tone') parts.push('mode=' + state.mode);
    if (state.ab !== 'off') parts.push('ab=' + encodeURIComponent(state.ab), 'split=' + +state.split.toFixed(4), 'side=' + state.side);
    return '#' + parts.join('&');
}
let writingHash = false;
function saveFragment() {
    const f = fragment();
    if (location.hash !== f) { writingHash = true; history.replaceState(null, '', f); writingHash = false; }
}

// ---- WebGL2 --------------------------------------------------------------------------------
const canvas = $('view');
const gl = canvas.getContext('webgl2', {antialias: false, preserveDrawingBuffer: true, premultipliedAlpha: false, alpha: false});
if (!gl) { $('error').textContent = 'WebGL2 is not available in this browser.'; throw new Error('no WebGL2'); }
// The GPU's limit, or a smaller one from the query string (?max-texture=N), which lets the tests
// exercise the tiling on small images.
const maxTexture = Math.min(gl.getParameter(gl.MAX_TEXTURE_SIZE),
                            Number(new URLSearchParams(location.search).get('max-texture')) || Infinity);
const vertexSource = '#version 300 es\nin vec2 a;\nvoid main() { gl_Position = vec4(a, 0.0, 1.0); }\n';
const programs = {};
function compile(type, source) {
    const sh = gl.createShader(type);
    gl.shaderSource(sh, source);
    gl.compileShader(sh);
    if (!gl.getShaderParameter(sh, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(sh));
    return sh;
}
function program(name) {
    if (programs[name]) return programs[name];
    const pr = gl.createProgram();
    gl.attachShader(pr, compile(gl.VERTEX_SHADER, vertexSource));
    gl.attachShader(pr, compile(gl.FRAGMENT_SHADER, config.shaders.common + '\n#line 1 1\n' + config.shaders[name]));
    gl.bindAttribLocation(pr, 0, 'a');
    gl.linkProgram(pr);
    if (!gl.getProgramParameter(pr, gl.LINK_STATUS)) throw new Error(name + ': ' + gl.getProgramInfoLog(pr));
    const uniforms = {};
    const count = gl.getProgramParameter(pr, gl.ACTIVE_UNIFORMS);
    for (let i = 0; i < count; ++i) {
        const info = gl.getActiveUniform(pr, i);
        uniforms[info.name] = {loc: gl.getUniformLocation(pr, info.name), type: info.type};
    }
    return (programs[name] = {pr, uniforms});
}
gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 3, -1, -1, 3]), gl.STATIC_DRAW);
gl.enableVertexAttribArray(0);
gl.vertexAttribPointer(0, 2, gl.FLOAT, false, 0, 0);

// Images wider or taller than the texture limit are split into tiles of at most that size,
// each drawn with its own origin.
function uploadTiles(pixels, internal = gl.RGB16F, type = gl.HALF_FLOAT) {
    const tiles = [];
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    for (let y0 = 0; y0 < H; y0 += maxTexture) {
        for (let x0 = 0; x0 < W; x0 += maxTexture) {
            const w = Math.min(maxTexture, W - x0), h = Math.min(maxTexture, H - y0);
            const tex = gl.createTexture();
            gl.bindTexture(gl.TEXTURE_2D, tex);
            gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
            gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
            gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
            gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
            gl.pixelStorei(gl.UNPACK_ROW_LENGTH, W);
            gl.pixelStorei(gl.UNPACK_SKIP_PIXELS, x0);
            gl.pixelStorei(gl.UNPACK_SKIP_ROWS, y0);
            gl.texImage2D(gl.TEXTURE_2D, 0, internal, w, h, 0, gl.RGB, type, pixels);
            tiles.push({tex, x0, y0, w, h});
        }
    }
    gl.pixelStorei(gl.UNPACK_ROW_LENGTH, 0);
    gl.pixelStorei(gl.UNPACK_SKIP_PIXELS, 0);
    gl.pixelStorei(gl.UNPACK_SKIP_ROWS, 0);
    return tiles;
}

function setUniform(u, v) {
    if (!u) return;
    if (Array.isArray(v)) gl.uniform3f(u.loc, v[0], v[1], v[2]);
    else if (u.type === gl.INT) gl.uniform1i(u.loc, v);
    else gl.uniform1f(u.loc, v);
}
// Draws `opName` with `params` on image `img` into the canvas columns [x0, x1).
const isBaked = (name) => baked.has(name) && !opByName[name].live;
function drawSide(opName, params, img, x0, x1, targetHeight = canvas.height) {
    if (isBaked(opName) && img.baked) {
        img = {stats: img.stats, tiles: img.baked[opName]};
        opName = 'baked';
        params = {exposure: 0};
    }
    const op = opByName[opName] || {name: opName, output: 'display-encoded', params: []};
    const {pr, uniforms} = program(opName);
    gl.useProgram(pr);
    const scale = f32(2 ** params.exposure);
    const values = {u_scale: scale, u_zoom: state.zoom, u_canvas_height: targetHeight,
                    u_mode: {tone: 0, false: 1, clip: 2}[state.mode], u_encode: 0, u_inv_gamma: 1};
    if (op.output === 'display-linear') {
        const e = params.encode;
        values.u_encode = e === 'srgb' ? 1 : e === 'linear' ? 3 : 2;
        if (values.u_encode === 2) values.u_inv_gamma = f32(1 / Number(e.slice(6)));
    }
    const lr = logRange(img);
    values.u_log_range = [lr[0] + params.exposure, lr[1] + params.exposure];
    for (const s of op.params) {
        const v = params[s.name];
        values['p_' + s.name.replace(/-/g, '_')] = s.type === 'flag' ? (v ? 1 : 0) : s.type === 'choice' ? s.choices.indexOf(v) : typeof v === 'number' ? f32(v) : 0;
    }
    Object.assign(values, (derive[opName] || (() => ({})))(params, img, scale));
    for (const [k, v] of Object.entries(values)) {
        if (k === 'u_log_range') { if (uniforms[k]) gl.uniform2f(uniforms[k].loc, v[0], v[1]); continue; }
        setUniform(uniforms[k], v);
    }
    gl.enable(gl.SCISSOR_TEST);
    gl.scissor(x0, 0, x1 - x0, targetHeight);
    gl.clearColor(0.125, 0.125, 0.125, 1);
    gl.clear(gl.COLOR_BUFFER_BIT);
    for (const t of img.tiles) {
        gl.activeTexture(gl.TEXTURE0);
        gl.bindTexture(gl.TEXTURE_2D, t.tex);
        gl.uniform1i(uniforms.u_image.loc, 0);
        gl.uniform2i(uniforms.u_size.loc, t.w, t.h);
        gl.uniform2f(uniforms.u_origin.loc, state.x - t.x0, state.y - t.y0);
        gl.drawArrays(gl.TRIANGLES, 0, 3);
    }
    gl.disable(gl.SCISSOR_TEST);
}
function logRange(img) {
    const lo = img.stats.p01 > 0 ? Math.log2(img.stats.p01) : -10;
    const hi = img.stats.max_luminance > 0 ? Math.log2(img.stats.max_luminance) : 0;
    return [lo, Math.max(hi, lo + 1)];
}

const images = [];
let frames = 0;
// The B side of an A/B comparison: "image" (IN2 with the same settings) or "op:<name>" (that
// operator with its defaults and the current exposure, on IN).
function sideB() {
    if (state.ab === 'image' && images[1]) return {op: state.op, params: state.params, img: images[1]};
    if (state.ab.startsWith('op:') && opByName[state.ab.slice(3)] && opByName[state.ab.slice(3)].live) {
        const name = state.ab.slice(3), params = defaults(opByName[name]);
        params.exposure = state.params.exposure;
        return {op: name, params, img: images[0]};
    }
    return null;
}
function render() {
    const dpr = window.devicePixelRatio || 1;
    const cw = Math.round(canvas.clientWidth * dpr), ch = Math.round(canvas.clientHeight * dpr);
    if (canvas.width !== cw || canvas.height !== ch) { canvas.width = cw; canvas.height = ch; }
    if (state.fit) {
        state.zoom = Math.min(cw / W, ch / H);
        state.x = (W - cw / state.zoom) / 2;
        state.y = (H - ch / state.zoom) / 2;
    }
    gl.viewport(0, 0, cw, ch);
    const b = sideB();
    try {
        if (!b || state.side === 'a') drawSide(state.op, state.params, images[0], 0, cw);
        else if (state.side === 'b') drawSide(b.op, b.params, b.img, 0, cw);
        else {
            const split = Math.round(state.split * cw);
            drawSide(state.op, state.params, images[0], 0, split);
            drawSide(b.op, b.params, b.img, split, cw);
        }
        $('messages').textContent = messages.join('\n');
        $('error').textContent = '';
    } catch (e) {
        $('error').textContent = String(e.message || e);
        throw e;
    }
    ++frames;
    $('zoom-text').textContent = (state.zoom >= 1 ? state.zoom.toFixed(2).replace(/\.?0+$/, '') + ':1' : '1:' + (1 / state.zoom).toFixed(2).replace(/\.?0+$/, ''));
    $('ab-side').textContent = b ? (state.side === 'split' ? 'split (drag with Shift)' : 'showing ' + state.side.toUpperCase()) : '';
    saveFragment();
    if (frames === 1) setTimeout(drawHistogram, 0);  // not on the first frame's path
    else drawHistogram();
}
let pending = false;
function schedule() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => { pending = false; render(); });
}

// ---- controls ------------------------------------------------------------------------------
function el(tag, props, ...children) {
    const e = document.createElement(tag);
    Object.assign(e, props);
    for (const c of children) e.append(c);
    return e;
}
function buildControls() {
    const op = opByName[state.op];
    $('op').value = state.op;
    $('op-help').textContent = op.summary + ' (' + op.scope + ', ' + op.output + ')';
    const box = $('params');
    box.replaceChildren();
    if (isBaked(op.name)) box.append(el('div', {className: 'help'}, 'rendered by hdrtone at its defaults (--bake)'));
    for (const s of isBaked(op.name) ? [] : op.params) {
        if (s.name === 'exposure' || s.name === op.local_switch) continue;
        const label = el('label', {title: s.help + ' (' + s.range + ')'}, s.name + (s.unit ? ' [' + s.unit + ']' : '') + ' ');
        const row = el('div', {className: 'row'});
        const set = (text) => {
            try { state.params[s.name] = parseValue(s, text); messages.length = 0; } catch (e) { messages.splice(0, messages.length, e.message); }
            schedule();
        };
        const v = state.params[s.name];
        if (s.type === 'flag') {
            const cb = el('input', {type: 'checkbox', checked: v});
            cb.onchange = () => set(cb.checked ? '1' : '0');
            label.append(cb);
        } else if (s.type === 'choice' || (s.type === 'text' && s.name === 'encode')) {
            const options = s.type === 'choice' ? s.choices : ['srgb', 'linear', 'gamma:2.2', 'gamma:1.8', 'gamma:2.4'];
            if (!options.includes(v)) options.push(v);
            const sel = el('select', {}, ...options.map((c) => el('option', {value: c, textContent: c})));
            sel.value = v;
            sel.onchange = () => set(sel.value);
            label.append(sel);
        } else {
            const numIn = el('input', {type: 'text', value: valueText(s, v), title: 'range ' + s.range});
            numIn.onchange = () => { set(numIn.value); buildControls(); };
            row.append(numIn);
            if (s.min !== null && s.max !== null) {
                const slider = el('input', {type: 'range', min: s.min, max: s.max, step: s.type === 'integer' ? 1 : (s.max - s.min) / 1000,
                                            value: v === null ? s.default : v});
                slider.oninput = () => { set(slider.value); numIn.value = slider.value; };
                row.prepend(slider);
            }
            if (s.auto) {
                const cb = el('input', {type: 'checkbox', checked: v === null, title: s.auto});
                cb.onchange = () => { set(cb.checked ? 'auto' : String(s.default)); buildControls(); };
                row.append(el('span', {className: 'help'}, 'auto'), cb);
            }
        }
        box.append(label, row);  // the help and the range are the label's tooltip
    }
    $('ev').value = state.params.exposure;
    $('ev-num').value = state.params.exposure;
    $('mode').value = state.mode;
    $('ab').value = state.ab;
    document.body.classList.toggle('bare', state.ui === 0);
}
function setExposure(ev) {
    state.params.exposure = Math.max(-64, Math.min(64, Math.round(ev * 1000) / 1000));
    $('ev').value = state.params.exposure;
    $('ev-num').value = state.params.exposure;
    schedule();
}
function initControls() {
    $('title').textContent = config.title + ' (' + W + 'x' + H + ')';
    $('op').replaceChildren(...liveOps.map((o) => el('option', {value: o.name, textContent: o.name})),
        ...config.baked.filter(isBaked).map((n) => el('option', {value: n, textContent: n + ' (baked, defaults)'})));
    const ab = $('ab');
    if (images[1]) ab.append(el('option', {value: 'image', textContent: 'IN2: ' + config.images[1].name}));
    for (const o of liveOps) ab.append(el('option', {value: 'op:' + o.name, textContent: 'operator ' + o.name + ' (defaults)'}));
    $('op').onchange = () => {
        const ev = state.params.exposure;
        state.op = $('op').value;
        state.params = defaults(opByName[state.op]);
        state.params.exposure = isBaked(state.op) ? 0 : ev;
        buildControls();
        schedule();
    };
    $('ev').oninput = () => setExposure(Number($('ev').value));
    $('ev-num').onchange = () => setExposure(Number($('ev-num').value) || 0);
    $('mode').onchange = () => { state.mode = $('mode').value; schedule(); };
    $('ab').onchange = () => { state.ab = $('ab').value; state.side = 'split'; schedule(); };
    $('ab-toggle').onclick = () => toggleSide();
    $('fit').onclick = () => { state.fit = true; schedule(); };
    $('one').onclick = () => zoomAt(1, canvas.width / 2, canvas.height / 2);
    const notLive = ops.filter((o) => !o.live);
    $('baked').textContent = 'not live: ' + notLive.map((o) => o.name + (baked.has(o.name) ? ' [baked]' : '') + ' (' + o.baked_only + ')').join('; ') +
        '. hdrtone view IN OUT --bake op,op renders them at view time.';
}
function toggleSide() {
    if (!sideB()) return;
    state.side = state.side === 'a' ? 'b' : 'a';
    schedule();
}
function zoomAt(zoom, cx, cy) {
    zoom = Math.max(1 / 64, Math.min(256, zoom));
    const ix = cx / state.zoom + state.x, iy = cy / state.zoom + state.y;
    state.fit = false;
    state.zoom = zoom;
    state.x = ix - cx / zoom;
    state.y = iy - cy / zoom;
    schedule();
}
function canvasPoint(e) {
    const r = canvas.getBoundingClientRect(), dpr = window.devicePixelRatio || 1;
    return [(e.clientX - r.left) * dpr, (e.clientY - r.top) * dpr];
}

// ---- probe: the file's values (as embedded, half floats) and the displayed code values ------
function probe(ix, iy) {
    if (ix < 0 || iy < 0 || ix >= W || iy >= H) return null;
    const k = 3 * (iy * W + ix);
    const rgb = [0, 1, 2].map((c) => halfTable ? halfTable[images[0].halves[k + c]] : halfToFloat(images[0].halves[k + c]));
    const cx = Math.floor((ix - state.x + 0.5) * state.zoom), cy = Math.floor((iy - state.y + 0.5) * state.zoom);
    let code = null;
    if (cx >= 0 && cy >= 0 && cx < canvas.width && cy < canvas.height) {
        const px = new Uint8Array(4);
        gl.readPixels(cx, canvas.height - 1 - cy, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
        code = [px[0], px[1], px[2]];
    }
    return {x: ix, y: iy, rgb, luminance: lum(rgb[0], rgb[1], rgb[2]), code};
}
function showProbe(p) {
    if (!p) { $('probe').textContent = ''; return; }
    const g = (v) => v.toPrecision(5);
    $('probe').textContent = 'pixel ' + p.x + ', ' + p.y + '\nlinear R ' + g(p.rgb[0]) + '  G ' + g(p.rgb[1]) + '  B ' + g(p.rgb[2]) +
        '\nluminance ' + g(p.luminance) + '\ndisplayed ' + (p.code ? p.code.join(' ') : '-');
}

// ---- histogram of log2 luminance with the tone curve over it --------------------------------
let histogram = null;
// Computed by hdrtone from the file (stats.histogram: counts of log2 L over [lo, hi]).
function computeHistogram() {
    const h = images[0].stats.histogram;
    histogram = {bins: h.bins, range: [h.lo, h.hi]};
}
// The tone curve: the current operator's shader run on grey pixels spanning the histogram's
// range (a strip drawn off screen), read back as code values.
let curveTarget = null;
function toneCurve() {
    const op = opByName[state.op];
    if (!curveTarget) {
        const tex = gl.createTexture();
        gl.bindTexture(gl.TEXTURE_2D, tex);
        gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, histogram.bins.length, 1, 0, gl.RGBA, gl.UNSIGNED_BYTE, null);
        const fb = gl.createFramebuffer();
        gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
        gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 0);
        const greyTex = gl.createTexture();
        curveTarget = {fb, greyTex};
        gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    }
    const histBins = histogram.bins.length;
    const grey = new Float32Array(3 * histBins);
    for (let i = 0; i < histBins; ++i) grey.fill(2 ** (histogram.range[0] + (i + 0.5) / histBins * (histogram.range[1] - histogram.range[0])), 3 * i, 3 * i + 3);
    gl.bindTexture(gl.TEXTURE_2D, curveTarget.greyTex);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB32F, histBins, 1, 0, gl.RGB, gl.FLOAT, grey);
    const saved = {x: state.x, y: state.y, zoom: state.zoom, mode: state.mode};
    Object.assign(state, {x: 0, y: 0, zoom: 1, mode: 'tone'});
    const img = {stats: images[0].stats, halves: images[0].halves, floats: images[0].floats, cache: images[0].cache, r05: images[0].r05,
                 tiles: [{tex: curveTarget.greyTex, x0: 0, y0: 0, w: histBins, h: 1}]};
    // Statistics stay those of the image: the curve is the one applied to it.
    gl.bindFramebuffer(gl.FRAMEBUFFER, curveTarget.fb);
    gl.viewport(0, 0, histBins, 1);
    try { drawSide(op.name, state.params, img, 0, histBins, 1); } finally { Object.assign(state, saved); }
    Object.assign(images[0], {cache: img.cache, r05: img.r05, floats: img.floats});
    const out = new Uint8Array(4 * histBins);
    gl.readPixels(0, 0, histBins, 1, gl.RGBA, gl.UNSIGNED_BYTE, out);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.viewport(0, 0, canvas.width, canvas.height);
    return out;
}
function drawHistogram() {
    if (state.ui === 0) return;
    if (!histogram) computeHistogram();
    const c = $('hist'), g = c.getContext('2d'), w = c.width, h = c.height;
    g.clearRect(0, 0, w, h);
    const histBins = histogram.bins.length;
    const max = Math.max(...histogram.bins) || 1;
    g.fillStyle = '#666';
    for (let i = 0; i < histBins; ++i) {
        const bh = Math.sqrt(histogram.bins[i] / max) * (h - 12);
        g.fillRect(i * w / histBins, h - 12 - bh, w / histBins, bh);
    }
    if (isBaked(state.op)) return;  // no curve for a baked result
    const curve = toneCurve();
    g.strokeStyle = '#fc3';
    g.beginPath();
    for (let i = 0; i < histBins; ++i) {
        const y = h - 12 - (curve[4 * i + 1] / 255) * (h - 12);
        if (i) g.lineTo((i + 0.5) * w / histBins, y); else g.moveTo((i + 0.5) * w / histBins, y);
    }
    g.stroke();
    g.fillStyle = '#aaa';
    g.fillText('log2 L ' + histogram.range[0].toFixed(1) + ' .. ' + histogram.range[1].toFixed(1) + ' (EV 0 input)', 2, h - 2);
}

// ---- input: mouse, wheel, keys -------------------------------------------------------------
function initInput() {
    let drag = null;
    canvas.addEventListener('mousedown', (e) => {
        const [cx, cy] = canvasPoint(e);
        drag = {cx, cy, x: state.x, y: state.y, wipe: e.shiftKey && sideB()};
    });
    window.addEventListener('mouseup', () => { drag = null; });
    canvas.addEventListener('mousemove', (e) => {
        const [cx, cy] = canvasPoint(e);
        if (drag && drag.wipe) { state.split = Math.max(0, Math.min(1, cx / canvas.width)); schedule(); }
        else if (drag) {
            state.fit = false;
            state.x = drag.x - (cx - drag.cx) / state.zoom;
            state.y = drag.y - (cy - drag.cy) / state.zoom;
            schedule();
        }
        showProbe(probe(Math.floor(cx / state.zoom + state.x), Math.floor(cy / state.zoom + state.y)));
    });
    canvas.addEventListener('wheel', (e) => {
        e.preventDefault();
        const [cx, cy] = canvasPoint(e);
        zoomAt(state.zoom * (e.deltaY < 0 ? 1.25 : 0.8), cx, cy);
    }, {passive: false});
    window.addEventListener('keydown', (e) => {
        if (e.target.tagName === 'INPUT' && e.target.type === 'text') return;
        const k = e.key;
        if (k === 'e') setExposure(state.params.exposure + 0.5);
        else if (k === 'E') setExposure(state.params.exposure - 0.5);
        else if (k === 'r' || k === 'R') setExposure(0);
        else if (k === 'f' || k === 'F') { state.fit = true; schedule(); }
        else if (k === '1') zoomAt(1, canvas.width / 2, canvas.height / 2);
        else if (k === '+' || k === '=') zoomAt(state.zoom * 2, canvas.width / 2, canvas.height / 2);
        else if (k === '-') zoomAt(state.zoom / 2, canvas.width / 2, canvas.height / 2);
        else if (k === 't' || k === 'T') toggleSide();
        else if (k === 'h' || k === 'H') { state.ui = state.ui ? 0 : 1; buildControls(); schedule(); }
        else return;
        e.preventDefault();
    });
    window.addEventListener('resize', schedule);
    window.addEventListener('hashchange', () => {
        if (writingHash) return;
        applyFragment();
        buildControls();
        schedule();
    });
}

// ---- start ---------------------------------------------------------------------------------
const start = performance.now();
const ready = (async () => {
    const marks = {};
    for (let i = 0; i < config.images.length; ++i) {
        const halves = await decodeImage(i);
        if (!i) marks.decoded_ms = performance.now();
        images.push({stats: config.images[i].stats, halves, tiles: uploadTiles(halves)});
    }
    marks.uploaded_ms = performance.now();
    images[0].baked = {};
    for (const [i, name] of config.baked.entries())
        images[0].baked[name] = uploadTiles(await inflate('hdrtone-baked-' + i), gl.RGB8, gl.UNSIGNED_BYTE);
    applyFragment();
    initControls();
    buildControls();
    initInput();
    render();
    gl.finish();
    // Milliseconds from navigation (the time origin) and from this script's start to the first
    // frame drawn (bench/view.sh reads them).
    return {first_frame_ms: performance.now(), script_start_ms: start, ...marks};
})();
// For tests and scripts: the state, the probe and the number of frames drawn.
window.hdrtoneView = {ready, state, probe, fragment, tiles: () => images[0].tiles.length, frames: () => frames, render: () => { render(); gl.finish(); return frames; }};
})();
