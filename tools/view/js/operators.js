// SPDX-License-Identifier: MIT
// The uniforms of every live operator's shader, computed from its parameters and the
// image's statistics as the operator's C++ source does.
// ---- statistics at an exposure: embedded at EV 0, scaled or recomputed for others ----------
// The log-average statistics of `op` for the input times `scale` (2^EV), then times `inner`
// (the operator's own scale, pattanaik00's --luminance-scale), rounded to float at each step as
// the pipeline and the operator do. Embedded by hdrtone for EV 0 at the default inner scale.
function logStats(img, op, scale, inner = 1) {
    const base = img.stats.log[op];
    if (scale === 1 && inner === base.scale) return base;
    const key = op + ':' + scale + ':' + inner;
    img.cache = img.cache || {};
    if (img.cache[key]) return img.cache[key];
    const v = floats(img), n = W * H;
    const x = inner === 1 ? (c) => f32(c * scale) : (c) => f32(f32(c * scale) * inner);
    let sum = 0, max = 0, minPos = Infinity, mean = 0;
    for (let i = 0; i < n; ++i) {
        const l = lum(x(v[3 * i]), x(v[3 * i + 1]), x(v[3 * i + 2]));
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
    'ferwerda96': (p, img, s) => ferwerda96Uniforms(p, img, s),
    'pattanaik00': (p, img, s) => pattanaik00Uniforms(p, img, s),
    'kimkautz08': (p, img, s) => kimkautz08Uniforms(p, img, s),
    'mai11': (p, img, s) => mai11Uniforms(img, s),
    'vanhateren06': () => config.constants.vanhateren06,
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

// ferwerda96 (src/tmo/ferwerda96.cpp): log10 of the threshold luminance for cones (photopic)
// and rods (scotopic), the paper's eqs. 1 and 2, and the scale factors of eqs. 7 and 8.
function logTviPhotopic(l) {
    const x = Math.log10(Math.max(l, 1e-30));
    if (x <= -2.6) return -0.72;
    if (x >= 1.9) return x - 1.255;
    return (0.249 * x + 0.65) ** 2.7 - 0.72;
}
function logTviScotopic(l) {
    const x = Math.log10(Math.max(l, 1e-30));
    if (x <= -3.94) return -2.86;
    if (x >= -1.44) return x - 0.395;
    return (0.405 * x + 1.6) ** 2.18 - 2.86;
}
function ferwerda96Uniforms(p, img, s) {
    const scale = f32(p['luminance-scale']), lDmax = f32(p['display-max']);
    const lDa = p['display-adaptation'] !== null ? f32(p['display-adaptation']) : lDmax / 2;
    let lWa = p['world-adaptation'] !== null ? f32(p['world-adaptation']) : 0;
    if (p['world-adaptation'] === null) {  // 5 x the log-average luminance, as pattanaik00's
        const st = logStats(img, 'ferwerda96', s, scale);
        lWa = 5 * (st.log_average - st.delta);
    }
    if (!(lWa > 0)) return {u_black: 1};
    const mC = 10 ** (logTviPhotopic(lDa) - logTviPhotopic(lWa)), mR = 10 ** (logTviScotopic(lDa) - logTviScotopic(lWa));
    const k = Math.max(0, (100 - lWa / 4) / (100 + lWa));  // the rods' share, sigma = 100 cd/m^2
    return {u_black: 0, u_cone: f32(mC / lDmax), u_rod: [1.05, 0.97, 1.27].map((tint) => f32(tint * mR * k / lDmax))};
}

// pattanaik00 (src/tmo/pattanaik00.cpp), static: the adaptation state from the log-average
// (5 x, unless --cone / --rod), the receptors' sigma^n and the DisplayMap, in double.
const pattanaikN = 0.73;
function sigmaCone(a) {
    const k = 1 / (5 * a + 1), k4 = k ** 4;
    return 12.9223 * a / (k4 * a + 0.171 * (1 - k4) * (1 - k4) * Math.cbrt(a));
}
function sigmaRod(a) {
    const j = 1 / (5e4 * a + 1), j2 = j * j, q = 1 - j2;
    return 2.5874 * a / (19000 * j2 * a + 0.2615 * q ** 4 * a ** (1 / 6));
}
function pattanaik00Uniforms(p, img, s) {
    const scale = f32(p['luminance-scale']);
    let fromImage = 0;
    if (p.cone === null || p.rod === null) {
        const st = logStats(img, 'pattanaik00', s, scale);
        fromImage = 5 * Math.max(st.log_average - st.delta, 1e-6);
    }
    const cone = p.cone !== null ? f32(p.cone) : fromImage, rod = p.rod !== null ? f32(p.rod) : fromImage;
    const coneBleach = 2e6 / (2e6 + cone), rodBleach = 0.04 / (0.04 + rod);
    const response = (l, sigma) => l ** pattanaikN / (l ** pattanaikN + sigma ** pattanaikN);
    const white = 5, dark = 32 / 5, display = 25;  // cd/m^2: the display's mid level
    const dWhite = display * white, dDark = display / dark, sigmaD = sigmaCone(display);
    const refWhiteD = response(dWhite, sigmaD), refDarkD = response(dDark, sigmaD);
    const slopeD = (refWhiteD - refDarkD) / (Math.log10(dWhite) - Math.log10(dDark));
    const sc = sigmaCone(cone), sr = sigmaRod(rod);
    const refWhiteS = coneBleach * response(cone * white, sc) + rodBleach * response(rod * white, sr);
    const refDarkS = coneBleach * response(cone / dark, sc) + rodBleach * response(rod / dark, sr);
    const mapScale = (refWhiteD - refDarkD) / (refWhiteS - refDarkS);
    let x = 0, y = 1, z = 0;
    if (mapScale !== 1) {
        if (refWhiteS > refWhiteD) [x, y, z] = [refWhiteS, Math.min(mapScale, 1), refWhiteD];
        else if (refDarkS < refDarkD) [x, y, z] = [refDarkS, Math.min(mapScale, 1), refDarkD];
    }
    return {u_cone_bleach: f32(coneBleach), u_rod_bleach: f32(rodBleach), u_cone_sigma_n: f32(sc ** pattanaikN),
            u_rod_sigma_n: f32(sr ** pattanaikN), u_x: x, u_y: y, u_z: z, u_gain: f32(sigmaD / dWhite), u_inv_slope_d: f32(1 / slopeD)};
}

// kimkautz08 (src/tmo/kimkautz08.cpp): mean and range of ln(L + 1e-6) of the exposed image,
// then the 1st and 99th percentiles of L_d (index floor(f N), as kth_smallest takes them).
// These depend on c1 and c2 as well, and the C++ operator has no statistics/map split to embed
// them from: computed here over the data, once per exposure and parameters.
function kthSmallest(a, k) {
    let lo = 0, hi = a.length - 1;
    while (lo < hi) {
        const pivot = a[(lo + hi) >> 1];
        let i = lo, j = hi;
        while (i <= j) {
            while (a[i] < pivot) ++i;
            while (a[j] > pivot) --j;
            if (i <= j) { const t = a[i]; a[i] = a[j]; a[j] = t; ++i; --j; }
        }
        if (k <= j) hi = j; else if (k >= i) lo = i; else break;
    }
    return a[k];
}
function kimkautz08Uniforms(p, img, s) {
    const key = ['kk08', s, p.c1, p.c2].join(':');
    img.cache = img.cache || {};
    if (!img.cache[key]) {
        const v = floats(img), n = W * H, delta = 1e-6;
        const l = new Float32Array(n);
        let sum = 0, min = Infinity, max = -Infinity;
        for (let i = 0; i < n; ++i) {
            l[i] = lum(f32(v[3 * i] * s), f32(v[3 * i + 1] * s), f32(v[3 * i + 2] * s));
            const g = Math.log(l[i] + delta);
            sum += g;
            if (g < min) min = g;
            if (g > max) max = g;
        }
        const mu = sum / n, d0 = max - min;
        const k1 = d0 > 0 ? Math.log(300 / 0.3) / d0 : 1;  // eq. 6, display 0.3 to 300 cd/m^2
        const sigma = d0 / f32(p.c1), invTwoVar = sigma > 0 ? 1 / (2 * sigma * sigma) : 0, c2 = f32(p.c2);
        for (let i = 0; i < n; ++i) {
            const d = Math.log(l[i] + delta) - mu, w = Math.exp(-d * d * invTwoVar);
            l[i] = Math.exp(c2 * ((1 - k1) * w + k1) * d + mu);  // eqs. 7, 8 (rounded to float)
        }
        const index = (f) => Math.min(n - 1, Math.floor(f * n));
        const lo = kthSmallest(l, index(0.01)), hi = kthSmallest(l, index(0.99));
        img.cache[key] = {u_mu: mu, u_k1: k1, u_inv_two_var: invTwoVar, u_lo: lo, u_hi: hi};
    }
    return img.cache[key];
}

// mai11 (src/tmo/mai11.cpp): the curve's nodes as hdrtone embeds them for EV 0; at other
// exposures the histogram of log10 luminance (floored) and the curve of eq. 17 (mai11_curve:
// the rise over bin k is p_k^(1/3) / sum_j p_j^(1/3)) are rebuilt here.
function mai11Uniforms(img, s) {
    const m = img.stats.mai11;
    const key = 'mai11:' + s;
    img.cache = img.cache || {};
    if (!img.cache[key]) {
        let nodes = m.nodes;
        if (s !== 1) {
            const v = floats(img), n = W * H, counts = new Float64Array(m.bins);
            for (let i = 0; i < n; ++i) {
                const l = lum(f32(v[3 * i] * s), f32(v[3 * i + 1] * s), f32(v[3 * i + 2] * s));
                const t = (f32(Math.log10(Math.max(l, m.floor))) - m.log_min) / m.delta;
                if (t >= 0 && t < m.bins) ++counts[Math.floor(t)];
            }
            const total = counts.reduce((a, c) => a + c, 0);
            const rise = Array.from(counts, (c) => Math.cbrt(total > 0 ? c / total : 1 / m.bins));
            const sum = rise.reduce((a, r) => a + r, 0);
            nodes = [0];
            let acc = 0;
            for (const r of rise) nodes.push(f32(Math.min(acc += r / sum, 1)));
            nodes[m.bins] = 1;
        }
        img.cache[key] = {'u_nodes[0]': new Float32Array(nodes), u_log_min: m.log_min, u_delta: m.delta, u_floor: m.floor};
    }
    return img.cache[key];
}
