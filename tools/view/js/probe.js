// SPDX-License-Identifier: MIT
// The pixel probe and the histogram of log2 luminance with the tone curve over it.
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
