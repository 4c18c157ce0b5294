// SPDX-License-Identifier: MIT
// Start: decode, upload, build the controls, draw the first frame.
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
