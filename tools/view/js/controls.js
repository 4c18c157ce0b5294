// SPDX-License-Identifier: MIT
// The controls generated from the registry table, and the mouse, wheel and keys.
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
        // Not the exposure (its own slider), nor what only the local operator reads: the page
        // runs the global one.
        if (s.name === 'exposure' || s.name === op.local_switch || s.local_only) continue;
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
