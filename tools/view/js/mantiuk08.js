// SPDX-License-Identifier: MIT
// mantiuk08 (Mantiuk, Daly, Kerofsky 2008) live: the page's port of src/tmo/mantiuk08_*.cpp.
// hdrtone embeds the conditional contrast counts of every band at EV 0 (paper statistics,
// tmo/mantiuk08_view_stats.hpp: they do not depend on the display, contrast, saturation, white,
// scene adaptation or pixels per degree, which only picks how many bands the curve uses); at
// other exposures and with --pfstmo-statistics the page counts them itself over the data
// (m08Density, as conditional_density does, in float). The tone curve is the quadratic
// program of mantiuk08_curve.cpp, solved here in double with the same iterations and
// tolerances (qpSolve, js/qp.js); the shader applies it as mantiuk08_apply.cpp does.
// ---- mantiuk08 ------------------------------------------------------------------------------
const m08 = config.constants.mantiuk08;
// From src/tmo/mantiuk08_curve.cpp: outer iterations and the weight of the anchor rows.
const m08MaxIterations = 200, m08AnchorWeight = 0.1;
const m08NodeLog = (i) => m08.log_min + m08.node_step * i;
function m08BandFrequency(f, ppd) { return 0.5 * ppd / 2 ** f; }
// band_count: bands down to 3 cycles/degree (that one included), at most max_bands.
function m08BandCount(ppd) { let f = 0; while (f < m08.max_bands - 1 && m08BandFrequency(f, ppd) > 3) ++f; return f + 1; }
// mantiuk08_visual.cpp: the transducer (eq. 6) and Daly's CSF (eq. 7).
function m08Transducer(contrast, sensitivity) {
    const w = Math.pow(10, Math.abs(contrast)) - 1, sw = sensitivity * w;
    const response = 3.291 * (Math.cbrt(1 + sw * sw * sw) - 1) / (0.2599 * Math.pow(3.433 + sw, 0.8));
    return contrast < 0 ? -response : response;
}
const m08Eps = 0.9, m08ImageArea = 1, m08Ra = 0.856 * Math.pow(0.5, 0.14);  // 1 deg^2 at 0.5 m
function m08S1(rho, a, b) {
    const br = b * m08Eps * rho;
    return Math.pow(Math.pow(3.23 * Math.pow(rho * rho * m08ImageArea, -0.3), 5) + 1, -0.2) * a * m08Eps * rho * Math.exp(-br) * Math.sqrt(1 + 0.06 * Math.exp(br));
}
function m08Csf(frequency, l) {
    if (!(frequency > 0)) return 0;
    const a = 0.801 * Math.pow(1 + 0.7 / l, -0.2), b = 0.3 * Math.pow(1 + 100 / l, 0.15);
    return 250 * Math.min(m08S1(frequency, a, b), m08S1(frequency / (m08Ra * 1 * 1), a, b));
}
// DisplayModel (mantiuk08_display.cpp).
const m08Reflected = (d) => d.reflectivity / Math.PI * d.ambient;
const m08DisplayLuminance = (d, v) => (d.peak - d.black) * Math.pow(Math.min(Math.max(v, 0), 1), d.gamma) + d.black + m08Reflected(d);
// An error of parameters that the CLI refuses together: shown on the page (render()).
const usageError = (message) => Object.assign(new Error(message), {usage: true});
// Mantiuk08Params from the page's parameters, as library_params (mantiuk08_specs.cpp) makes them.
function m08Params(p) {
    const d = {...m08.displays[p.display]};
    for (const [name, key] of [['display-gamma', 'gamma'], ['display-peak', 'peak'], ['display-black', 'black'],
                               ['display-reflectivity', 'reflectivity'], ['ambient', 'ambient']])
        if (p[name] !== null) d[key] = p[name];
    if (!(d.black < d.peak)) throw usageError('mantiuk08: the display\'s black (' + d.black + ' cd/m^2) must be below its peak (' + d.peak + ' cd/m^2)');
    const vd = p['viewing-distance'], sh = p['screen-height'];
    if ((vd === null) !== (sh === null)) throw usageError('mantiuk08: --viewing-distance and --screen-height go together');
    const ppd = vd !== null ? Math.max(H, 1) / (2 * Math.atan(0.5 * sh / vd) * 180 / Math.PI) : p.ppd;
    return {display: d, ppd, contrast: p.contrast, saturation: p.saturation, white_y: p['white-y'],
            scene_adaptation: p['scene-adaptation'], pfstmo: !!p['pfstmo-statistics']};
}

// ---- statistics: counts[(f * bins + g) * nodes + x] -----------------------------------------
// The embedded counts (EV 0, paper statistics) of the first `bands` bands.
function m08Embedded(img, bands) {
    const nodes = m08.node_count, bins = m08.contrast_bins, counts = new Float64Array(bands * bins * nodes);
    img.stats.mantiuk08.bands.slice(0, bands).forEach((b, f) => {
        const span = b.x1 - b.x0 + 1;
        for (let g = 0; g < bins; ++g)
            for (let x = b.x0; x <= b.x1; ++x) counts[(f * bins + g) * nodes + x] = b.c[g * span + x - b.x0];
    });
    return counts;
}
// conditional_density (mantiuk08_stats.cpp) over the page's data times `scale`, in float as the
// C++ does (the 5-tap a-trous filter, mirror boundary), in two steps. m08Planes: per band and
// pixel, the background (log10) and the contrast bin (-1 for the bin below the first, which
// pfstmo's rounding counts in it; 127: none). m08Count: the counts, with the backgrounds moved by
// `shift`, and the fix-ups. The exposure moves every log luminance by log10(scale) and leaves the
// contrasts as they are (the filter is linear, its taps sum to 1): planes made once serve every
// exposure that keeps the luminance floor and ceiling of the statistics out of the way.
function m08Planes(img, scale, bands) {
    const v = floats(img), n = W * H, bins = m08.contrast_bins, centre = m08.contrast_centre;
    const kernel = [0.05, 0.25, 0.4, 0.25, 0.05].map(f32);
    let high = new Float32Array(n), low = new Float32Array(n);
    const temp = new Float32Array(n), ceiling = f32(m08.luminance_ceiling);
    let smallest = ceiling, largest = 0;
    for (let i = 0; i < n; ++i) {
        const l = lum(f32(v[3 * i] * scale), f32(v[3 * i + 1] * scale), f32(v[3 * i + 2] * scale));
        high[i] = l;
        if (l > 0 && l < smallest) smallest = l;
        if (l > largest) largest = l;
    }
    const floorValue = Math.max(smallest, f32(m08.luminance_floor));
    for (let i = 0; i < n; ++i) high[i] = Math.log10(Math.min(high[i] >= floorValue ? high[i] : floorValue, ceiling));
    const mirror = (i, len) => {
        if (len === 1) return 0;
        const period = 2 * (len - 1);
        i %= period;
        if (i < 0) i += period;
        return i < len ? i : period - i;
    };
    const planes = {scale, bands, smallest, largest, background: [], bin: []};
    for (let f = 0; f < bands; ++f) {
        const step = 1 << f;
        for (let y = 0; y < H; ++y) {
            const o = y * W, inner0 = 2 * step, inner1 = W - 2 * step;
            for (let x = 0; x < W; ++x) {
                let sum = 0;
                if (x >= inner0 && x < inner1) for (let k = 0; k < 5; ++k) sum = f32(sum + f32(high[o + x + (k - 2) * step] * kernel[k]));
                else for (let k = 0; k < 5; ++k) sum = f32(sum + f32(high[o + mirror(x + (k - 2) * step, W)] * kernel[k]));
                temp[o + x] = sum;
            }
        }
        const rows = [0, 0, 0, 0, 0];
        for (let y = 0; y < H; ++y) {
            for (let k = 0; k < 5; ++k) rows[k] = mirror(y + (k - 2) * step, H) * W;
            const o = y * W;
            for (let x = 0; x < W; ++x) {
                let sum = 0;
                for (let k = 0; k < 5; ++k) sum = f32(sum + f32(temp[rows[k] + x] * kernel[k]));
                low[o + x] = sum;
            }
        }
        const bin = new Int8Array(n);
        for (let i = 0; i < n; ++i) {
            const g = f32(high[i] - low[i]);
            let gi = Math.floor((g + m08.contrast_max) / m08.node_step + 0.5);
            if (gi < -1 || gi >= bins) gi = 127;
            else if (g > m08.discrimination_threshold && g < m08.node_step / 2) gi = centre + 1;
            else if (g < -m08.discrimination_threshold && g > -m08.node_step / 2) gi = centre - 1;
            bin[i] = gi;
        }
        planes.background.push(low.slice());
        planes.bin.push(bin);
        [high, low] = [low, high];
    }
    return planes;
}
function m08Count(planes, shift, pfstmo, bands) {
    const n = W * H, nodes = m08.node_count, bins = m08.contrast_bins, centre = m08.contrast_centre;
    const counts = new Float64Array(bands * bins * nodes);
    const round = pfstmo ? Math.trunc : Math.floor;
    for (let f = 0; f < bands; ++f) {
        const base = f * bins * nodes, background = planes.background[f], bin = planes.bin[f];
        for (let i = 0; i < n; ++i) {
            let gi = bin[i];
            if (gi === 127 || (gi === -1 && !pfstmo)) continue;
            if (gi === -1) gi = 0;  // (int)(v + 0.5) of pfstmo: towards zero
            const xi = round((background[i] + shift - m08.log_min) / m08.node_step + 0.5);
            if (xi < 0 || xi >= nodes) continue;
            ++counts[base + gi * nodes + xi];
        }
        for (let x = 0; x < nodes; ++x) {
            if (counts[base + centre * nodes + x] === 0) continue;
            let gradient = false;
            for (let g = 0; g < bins; ++g) if (g !== centre && counts[base + g * nodes + x] !== 0) gradient = true;
            if (!gradient || pfstmo) { ++counts[base + (centre + 1) * nodes + x]; ++counts[base + (centre - 1) * nodes + x]; }
        }
    }
    return counts;
}
// The counts at `scale`: from the planes of EV 0 moved by log10(scale) when the floor (the
// smallest positive luminance, at least 1e-8) and the ceiling (1e8) scale with the image at
// both exposures; otherwise from planes of that exposure.
function m08Density(img, scale, pfstmo, bands) {
    const fits = (p, k) => p.smallest * k >= m08.luminance_floor && p.largest * k <= m08.luminance_ceiling;
    let p = img.m08Planes;
    if (!p || p.bands < bands) p = img.m08Planes = m08Planes(img, 1, Math.max(bands, p ? p.bands : 0));
    if (fits(p, 1) && fits(p, scale)) return m08Count(p, Math.log10(scale), pfstmo, bands);
    return m08Count(m08Planes(img, scale, bands), 0, pfstmo, bands);
}
// The total of conditional_density: every count outside the centre bin, at nodes whose centre
// bin is not empty.
function m08Total(counts, bands) {
    const nodes = m08.node_count, bins = m08.contrast_bins, centre = m08.contrast_centre;
    let total = 0;
    for (let f = 0; f < bands; ++f)
        for (let x = 0; x < nodes; ++x) {
            const base = f * bins * nodes + x;
            if (counts[base + centre * nodes] === 0) continue;
            for (let g = 0; g < bins; ++g) if (g !== centre) total += counts[base + g * nodes];
        }
    return total;
}

// ---- the tone curve: optimise_tone_curve (mantiuk08_curve.cpp) ------------------------------
// Returns {y, s}: log10 display luminance and colour exponent per node.
function m08Curve(density, P) {
    const nodes = m08.node_count, intervals = nodes - 1, bins = m08.contrast_bins, {counts, bands, total: sum, skipTop} = density;
    const at = (x, g, f) => counts[(f * bins + g) * nodes + x];
    const d = P.display;
    const minL = m08DisplayLuminance(d, 0), maxL = m08DisplayLuminance(d, 1);
    const logBlack = Math.log10(minL), range = Math.log10(maxL / minL), e = P.contrast;
    const maxOffset = (bins - 1) / 2, topOffset = skipTop ? maxOffset - 1 : maxOffset, lastNode = skipTop ? nodes - 2 : nodes - 1;
    const used = new Array(intervals).fill(false);
    let lo = intervals, hi = -1;
    const forEachCell = (fn) => {
        for (let f = 0; f < bands; ++f)
            for (let i = 0; i < nodes; ++i)
                for (let j = Math.max(0, i - maxOffset); j <= Math.min(lastNode, i + topOffset); ++j)
                    if (j !== i && at(i, j - i + maxOffset, f) !== 0) fn(f, i, j);
    };
    forEachCell((f, i, j) => {
        const from = Math.min(i, j), to = Math.max(i, j);
        for (let l = from; l < to; ++l) used[l] = true;
        lo = Math.min(lo, from);
        hi = Math.max(hi, to - 1);
    });
    let whiteNode = -1;
    if (P.white_y !== null && P.white_y > 0) {
        const w = Math.log10(P.white_y);
        whiteNode = 0;
        for (let i = intervals - 1; i >= 0; --i) if (m08NodeLog(i) <= w) { whiteNode = i; break; }
        used[whiteNode] = true;
        lo = Math.min(lo, whiteNode);
        hi = Math.max(hi, whiteNode);
    }
    if (hi < lo) return {y: new Array(nodes).fill(logBlack + range), s: new Array(nodes).fill(1), iterations: 0};
    // make_variables: used intervals, and one unknown per run of unused ones between them.
    const ofInterval = new Array(intervals).fill(-1), start = [], end = [];
    for (let l = lo; l <= hi; ++l) {
        if (!used[l] && l > lo && !used[l - 1]) continue;
        ofInterval[l] = start.length;
        start.push(l);
    }
    for (const s0 of start) {
        let en = s0 + 1;
        if (!used[s0]) while (en <= hi && !used[en]) ++en;
        end.push(en);
    }
    const n = start.length;
    const rowOver = (from, to) => {
        const r = {first: -1, last: -1};
        for (let l = from; l < to; ++l) {
            const k = ofInterval[l];
            if (k < 0) continue;
            if (r.first < 0) r.first = k;
            r.last = k;
        }
        return r;
    };
    const curveFrom = (x, y) => {
        let total = 0;
        for (const v of x) total += v;
        let level = logBlack + Math.max(0, range - total);
        y.fill(level);
        for (let k = 0; k < n; ++k) {
            const len = end[k] - start[k];
            for (let l = start[k]; l < end[k]; ++l) y[l] = level + x[k] * (l - start[k]) / len;
            level += x[k];
            y[end[k]] = level;
        }
        for (let i = n ? end[n - 1] : 0; i < nodes; ++i) y[i] = level;
    };
    const sceneS = [];
    for (let f = 0; f < bands; ++f) sceneS.push(m08Csf(m08BandFrequency(f, P.ppd), P.scene_adaptation));
    const total = sum > 0 ? sum : 1;
    const rows = [];
    forEachCell((f, i, j) => {
        const from = Math.min(i, j), to = Math.max(i, j), r = rowOver(from, to);
        r.band = f;
        r.background = i;
        r.weight = at(i, j - i + maxOffset, f) / total;
        r.target = m08Transducer(e * (m08NodeLog(to) - m08NodeLog(from)), sceneS[f]);
        rows.push(r);
    });
    if (whiteNode >= 0) rows.push({...rowOver(whiteNode, intervals), band: 0, background: whiteNode, weight: m08AnchorWeight, target: 0});
    for (let k = 0; k < n; ++k) {
        if (used[start[k]]) continue;
        const from = start[k], to = end[k];
        rows.push({...rowOver(from, to), band: bands - 1, background: to, weight: m08AnchorWeight,
                   target: m08Transducer(e * (m08NodeLog(to) - m08NodeLog(from)), sceneS[bands - 1])});
    }
    const problem = {n, Q: new Float64Array(n * n), q: new Float64Array(n), C: new Float64Array((n + 1) * n), d: new Float64Array(n + 1)};
    for (let k = 0; k < n; ++k) { problem.C[k * n + k] = 1; problem.C[n * n + k] = -1; }
    problem.d[n] = -range;
    let x = new Array(n).fill(range / n);
    // The display's sensitivity is needed at the rows' (band, background) pairs only.
    const y = new Array(nodes), prefix = new Float64Array(n + 1), dispS = new Float64Array(bands * nodes);
    const needed = new Uint8Array(bands * nodes);
    for (const r of rows) needed[r.band * nodes + r.background] = 1;
    const pairs = [];
    for (let i = 0; i < needed.length; ++i) if (needed[i]) pairs.push(i);
    const pairH = new Float64Array(n * n), pairF = new Float64Array(n * n);
    const options = {max_iterations: m08.qp_max_iterations, tolerance: m08.qp_tolerance};
    let iterations;
    for (iterations = 1; iterations <= m08MaxIterations; ++iterations) {
        curveFrom(x, y);
        for (const i of pairs) dispS[i] = m08Csf(m08BandFrequency(Math.floor(i / nodes), P.ppd), Math.pow(10, y[i % nodes]));
        for (let k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + x[k];
        pairH.fill(0);
        pairF.fill(0);
        for (const r of rows) {
            const contrast = prefix[r.last + 1] - prefix[r.first];
            const sens = dispS[r.band * nodes + r.background];
            const k = m08Transducer(contrast, sens) / (Math.abs(contrast) < 1e-4 ? 1 : contrast);
            const p = r.first * n + r.last;
            pairH[p] += r.weight * k * k;
            pairF[p] += r.weight * k * r.target;
        }
        problem.Q.fill(0);
        problem.q.fill(0);
        for (let a = 0; a < n; ++a)
            for (let b = a; b < n; ++b) {
                const h = pairH[a * n + b], g = pairF[a * n + b];
                if (h === 0 && g === 0) continue;
                for (let i = a; i <= b; ++i) {
                    problem.q[i] -= g;
                    for (let j = a; j <= b; ++j) problem.Q[i * n + j] += h;
                }
            }
        const solution = qpSolve(problem, options, x);
        if (!solution.converged) break;
        let change = 0;
        for (let k = 0; k < n; ++k) change = Math.max(change, Math.abs(solution.x[k] - x[k]));
        x = x.map((_, k) => Math.max(0, solution.x[k]));
        if (change <= m08.node_step / 10) break;
    }
    curveFrom(x, y);
    const logPeak = logBlack + range;
    for (let i = 0; i < nodes; ++i) y[i] = Math.min(Math.max(y[i], logBlack), logPeak);
    const s = new Array(nodes);
    for (let i = 0; i + 1 < nodes; ++i) s[i] = P.saturation * m08Saturation(f32(Math.max((y[i + 1] - y[i]) / m08.node_step, 0)));
    s[nodes - 1] = s[nodes - 2];
    return {y, s, iterations: Math.min(iterations, m08MaxIterations)};
}
// mantiuk09_saturation (tmo/color_transfer.cpp) in float.
function m08Saturation(c) {
    if (!(c > 0)) return 0;
    const ck = f32(Math.pow(c, f32(0.82)));
    return f32(f32(f32(1 + f32(1.48)) * ck) / f32(1 + f32(f32(1.48) * ck)));
}

// The shader's uniforms: the curve per node as vec4s (y, s of node 2k, y, s of node 2k + 1) and
// the inverse display model's offset, gain and 1 / gamma, in float as mantiuk08_apply.cpp has
// them. Statistics and curves are kept per exposure and parameters; the solve time of the last
// curve is in m08Timing (bench/results/2026-12-18_view_mantiuk08.md).
const m08Timing = {};
function mantiuk08Uniforms(p, img, scale) {
    const P = m08Params(p);
    const bands = m08BandCount(P.ppd);
    // Kept with the image's statistics (the object the config holds): m08Early fills it before
    // the pixels are decoded.
    const cache = img.stats.m08Cache || (img.stats.m08Cache = {});
    const key = 'm08:' + JSON.stringify([scale, P]);
    if (!cache[key]) {
        const t0 = performance.now();
        const statsKey = 'm08-stats:' + [scale, P.pfstmo, bands].join(':');
        if (!cache[statsKey]) {
            const counts = scale === 1 && !P.pfstmo ? m08Embedded(img, bands) : m08Density(img, scale, P.pfstmo, bands);
            cache[statsKey] = {counts, bands, total: m08Total(counts, bands), skipTop: P.pfstmo};
        }
        const t1 = performance.now();
        const curve = m08Curve(cache[statsKey], P);
        m08Timing.statistics_ms = t1 - t0;
        m08Timing.solve_ms = performance.now() - t1;
        m08Timing.iterations = curve.iterations;
        const packed = new Float32Array(4 * Math.ceil(m08.node_count / 2));
        for (let i = 0; i < m08.node_count; ++i) { packed[2 * i] = curve.y[i]; packed[2 * i + 1] = curve.s[i]; }
        const d = P.display;
        cache[key] = {'u_curve[0]': packed, u_offset: f32(d.black + m08Reflected(d)), u_gain: f32(1 / (d.peak - d.black)),
                          u_display_inv_gamma: f32(1 / d.gamma), u_log_min: m08.log_min, u_inv_step: 1 / m08.node_step,
                          u_floor: f32(m08.luminance_floor)};
    }
    return cache[key];
}
derive['mantiuk08'] = mantiuk08Uniforms;
// A page opened on mantiuk08 at EV 0 with the paper's statistics needs only the embedded counts:
// its curve is solved while the parser still reads the pixels, not before the first frame.
function m08Early(op, params) {
    if (op !== 'mantiuk08' || params.exposure !== 0 || params['pfstmo-statistics']) return;
    setTimeout(() => { try { mantiuk08Uniforms(params, {stats: config.images[0].stats}, 1); } catch (e) { /* the frame shows it */ } }, 0);
}
