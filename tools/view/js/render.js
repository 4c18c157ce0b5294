// SPDX-License-Identifier: MIT
// WebGL2: programs, textures (tiled above the texture limit) and drawing the view.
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
// Programs are compiled and linked as soon as they are asked for and checked at their first
// use (program()): the GPU process compiles while the page goes on (the first one while the
// parser reads the data).
const linking = {};
function startProgram(name) {
    if (programs[name] || linking[name]) return;
    const pr = gl.createProgram();
    const shaders = [[gl.VERTEX_SHADER, vertexSource],
                     [gl.FRAGMENT_SHADER, config.shaders.common + '\n#line 1 1\n' + config.shaders[name]]].map(([type, source]) => {
        const sh = gl.createShader(type);
        gl.shaderSource(sh, source);
        gl.compileShader(sh);
        gl.attachShader(pr, sh);
        return sh;
    });
    gl.bindAttribLocation(pr, 0, 'a');
    gl.linkProgram(pr);
    gl.flush();
    linking[name] = {pr, shaders};
}
function program(name) {
    if (programs[name]) return programs[name];
    startProgram(name);
    const {pr, shaders} = linking[name];
    delete linking[name];
    if (!gl.getProgramParameter(pr, gl.LINK_STATUS))
        throw new Error(name + ': ' + (shaders.map((sh) => gl.getShaderInfoLog(sh)).join('') || gl.getProgramInfoLog(pr)));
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
function allocateTiles(internal) {
    const tiles = [];
    for (let y0 = 0; y0 < H; y0 += maxTexture) {
        for (let x0 = 0; x0 < W; x0 += maxTexture) {
            const w = Math.min(maxTexture, W - x0), h = Math.min(maxTexture, H - y0);
            const tex = gl.createTexture();
            gl.bindTexture(gl.TEXTURE_2D, tex);
            gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
            gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
            gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
            gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
            gl.texStorage2D(gl.TEXTURE_2D, 1, internal, w, h);
            tiles.push({tex, x0, y0, w, h});
        }
    }
    return tiles;
}
// Rows [y0, y0 + rows) of `pixels` (RGB, the whole image's width) into the tiles they fall in.
function uploadRows(tiles, pixels, y0, rows, type) {
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    gl.pixelStorei(gl.UNPACK_ROW_LENGTH, W);
    for (const t of tiles) {
        const top = Math.max(y0, t.y0), bottom = Math.min(y0 + rows, t.y0 + t.h);
        if (top >= bottom) continue;
        gl.bindTexture(gl.TEXTURE_2D, t.tex);
        gl.pixelStorei(gl.UNPACK_SKIP_PIXELS, t.x0);
        gl.pixelStorei(gl.UNPACK_SKIP_ROWS, top);
        gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, top - t.y0, t.w, bottom - top, gl.RGB, type, pixels);
    }
    gl.pixelStorei(gl.UNPACK_ROW_LENGTH, 0);
    gl.pixelStorei(gl.UNPACK_SKIP_PIXELS, 0);
    gl.pixelStorei(gl.UNPACK_SKIP_ROWS, 0);
    gl.flush();
}

function setUniform(u, v) {
    if (!u) return;
    if (v instanceof Float32Array) (u.type === gl.FLOAT_VEC4 ? gl.uniform4fv : gl.uniform1fv).call(gl, u.loc, v);
    else if (Array.isArray(v)) gl.uniform3f(u.loc, v[0], v[1], v[2]);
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
        // Parameters the CLI would refuse together (e.usage): the message is the answer, as the
        // CLI's is; anything else is a bug of the page.
        if (!e.usage) throw e;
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
