// SPDX-License-Identifier: MIT
// The page's port of src/core/qp.cpp (the same algorithm, order of operations, iterations and
// tolerances, in double): a primal-dual interior point with Mehrotra's predictor-corrector for
//     minimise 1/2 x'Qx + q'x  subject to  Cx >= d
// (Nocedal & Wright, Algorithm 16.4). p = {n, Q (n x n, row-major), q, C (m x n), d}; returns
// {x, iterations, converged}. Used by mantiuk08's tone curve (js/mantiuk08.js).
// ---- quadratic program ----------------------------------------------------------------------
function qpSolve(p, options, start) {
    const n = p.n, m = p.d.length;
    const normInf = (a) => { let v = 0; for (let i = 0; i < a.length; ++i) v = Math.max(v, Math.abs(a[i])); return v; };
    // Sparse rows of C: the identity and one dense row, for mantiuk08.
    const cs = [], cc = [], cv = [];
    for (let i = 0; i < m; ++i) {
        cs.push(cc.length);
        for (let j = 0; j < n; ++j) {
            const c = p.C[i * n + j];
            if (c !== 0) { cc.push(j); cv.push(c); }
        }
    }
    cs.push(cc.length);
    const multiply = (x, out) => {
        for (let i = 0; i < m; ++i) { let v = 0; for (let k = cs[i]; k < cs[i + 1]; ++k) v += cv[k] * x[cc[k]]; out[i] = v; }
    };
    const multiplyT = (y, out) => {
        out.fill(0);
        for (let i = 0; i < m; ++i) for (let k = cs[i]; k < cs[i + 1]; ++k) out[cc[k]] += cv[k] * y[i];
    };
    const cholesky = (a) => {
        for (let j = 0; j < n; ++j) {
            let diag = a[j * n + j];
            for (let k = 0; k < j; ++k) diag -= a[j * n + k] * a[j * n + k];
            if (!(diag > 0)) return false;
            const l = Math.sqrt(diag);
            a[j * n + j] = l;
            for (let i = j + 1; i < n; ++i) {
                let v = a[i * n + j];
                for (let k = 0; k < j; ++k) v -= a[i * n + k] * a[j * n + k];
                a[i * n + j] = v / l;
            }
        }
        return true;
    };
    const choleskySolve = (l, b) => {
        for (let i = 0; i < n; ++i) { let v = b[i]; for (let k = 0; k < i; ++k) v -= l[i * n + k] * b[k]; b[i] = v / l[i * n + i]; }
        for (let i = n - 1; i >= 0; --i) { let v = b[i]; for (let k = i + 1; k < n; ++k) v -= l[k * n + i] * b[k]; b[i] = v / l[i * n + i]; }
    };
    const maxStep = (v, dv) => { let s = 1; for (let i = 0; i < v.length; ++i) if (dv[i] < 0) s = Math.min(s, -v[i] / dv[i]); return s; };

    const x = new Float64Array(n);
    if (start) x.set(start);
    const s = new Float64Array(m), z = new Float64Array(m).fill(1);
    multiply(x, s);
    for (let i = 0; i < m; ++i) s[i] = Math.max(s[i] - p.d[i], 1);
    const scaleQ = 1 + normInf(p.q), scaleD = 1 + normInf(p.d);
    const V = (k) => new Float64Array(k);
    const rd = V(n), rp = V(m), qx = V(n), ctz = V(n), cx = V(m), dx = V(n), ds = V(m), dz = V(m), dxA = V(n), dsA = V(m), dzA = V(m);
    const w = V(m), tmp = V(m), tmpN = V(n), k = V(n * n);
    const direction = (rc, outDx, outDs, outDz) => {
        for (let i = 0; i < m; ++i) tmp[i] = (rc[i] + z[i] * rp[i]) / s[i];
        multiplyT(tmp, tmpN);
        for (let j = 0; j < n; ++j) outDx[j] = -rd[j] - tmpN[j];
        choleskySolve(k, outDx);
        multiply(outDx, outDs);
        for (let i = 0; i < m; ++i) {
            outDs[i] += rp[i];
            outDz[i] = (-rc[i] - z[i] * outDs[i]) / s[i];
        }
    };
    const r = {x, iterations: 0, converged: false};
    for (r.iterations = 0; r.iterations < options.max_iterations; ++r.iterations) {
        for (let i = 0; i < n; ++i) { let v = 0; for (let j = 0; j < n; ++j) v += p.Q[i * n + j] * x[j]; qx[i] = v; }
        multiplyT(z, ctz);
        for (let i = 0; i < n; ++i) rd[i] = qx[i] + p.q[i] - ctz[i];
        multiply(x, cx);
        for (let i = 0; i < m; ++i) rp[i] = cx[i] - s[i] - p.d[i];
        let sz = 0;
        for (let i = 0; i < m; ++i) sz += s[i] * z[i];
        const mu = m > 0 ? sz / m : 0;
        if (mu <= options.tolerance && normInf(rd) <= options.tolerance * scaleQ && normInf(rp) <= options.tolerance * scaleD) {
            r.converged = true;
            break;
        }
        // K = Q + C' diag(z/s) C, regularised slightly if the factorisation fails.
        for (let reg = 0; ; reg = Math.max(1e-12, reg * 100)) {
            k.set(p.Q);
            for (let i = 0; i < m; ++i) {
                const wi = z[i] / s[i];
                for (let a = cs[i]; a < cs[i + 1]; ++a)
                    for (let b = cs[i]; b < cs[i + 1]; ++b) k[cc[a] * n + cc[b]] += wi * cv[a] * cv[b];
            }
            const diagScale = 1 + normInf(k);
            for (let j = 0; j < n; ++j) k[j * n + j] += reg * diagScale;
            if (cholesky(k)) break;
            if (reg > 1) return r;  // hopeless: not convex
        }
        for (let i = 0; i < m; ++i) w[i] = s[i] * z[i];
        direction(w, dxA, dsA, dzA);
        const stepA = Math.min(maxStep(s, dsA), maxStep(z, dzA));
        let muA = 0;
        for (let i = 0; i < m; ++i) muA += (s[i] + stepA * dsA[i]) * (z[i] + stepA * dzA[i]);
        muA = m > 0 ? muA / m : 0;
        const sigma = mu > 0 ? Math.pow(muA / mu, 3) : 0;
        for (let i = 0; i < m; ++i) w[i] = s[i] * z[i] + dsA[i] * dzA[i] - sigma * mu;
        direction(w, dx, ds, dz);
        const step = Math.min(1, 0.995 * Math.min(maxStep(s, ds), maxStep(z, dz)));
        for (let j = 0; j < n; ++j) x[j] += step * dx[j];
        for (let i = 0; i < m; ++i) { s[i] += step * ds[i]; z[i] += step * dz[i]; }
    }
    return r;
}
