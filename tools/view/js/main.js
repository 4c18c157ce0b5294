// SPDX-License-Identifier: MIT
// Start: decode, upload, build the controls, draw the first frame.
// ---- start ---------------------------------------------------------------------------------
const start = performance.now();
// This script comes before the data in the page: the current operator's program compiles while
// the parser reads the data.
applyFragment();
startProgram(isBaked(state.op) ? 'baked' : state.op);
m08Early(state.op, state.params);
// Images are decoded and uploaded band by band as the parser hands their chunks over.
const decoding = config.images.map((_, i) => decodeImage(i));
const ready = (async () => {
    if (document.readyState === 'loading') await new Promise((r) => document.addEventListener('DOMContentLoaded', r, {once: true}));
    mark('parsed_ms');
    for (let i = 0; i < config.images.length; ++i) {
        images.push({stats: config.images[i].stats, ...await decoding[i]});
        mark('decoded_ms');
    }
    images[0].baked = {};
    for (const [i, name] of config.baked.entries()) {
        const tiles = allocateTiles(gl.RGB8);
        uploadRows(tiles, await inflate('hdrtone-baked-' + i), 0, H, gl.UNSIGNED_BYTE);
        images[0].baked[name] = tiles;
    }
    applyFragment();
    initControls();
    buildControls();
    initInput();
    mark('controls_ms');
    render();
    gl.finish();
    // Milliseconds from navigation (the time origin) and from this script's start to the first
    // frame drawn (bench/view.sh reads them).
    return {first_frame_ms: performance.now(), script_start_ms: start, ...marks};
})();
// For tests and scripts: the state, the probe and the number of frames drawn.
window.hdrtoneView = {ready, state, probe, fragment, tiles: () => images[0].tiles.length, frames: () => frames, mantiuk08Timing: () => ({...m08Timing}), render: () => { render(); gl.finish(); return frames; }};
