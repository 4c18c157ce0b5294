// SPDX-License-Identifier: MIT
// The state of the view: parameters parsed and checked as the CLI does, and the URL fragment.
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
        if (op.local_switch === s.name || s.local_only) continue;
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
