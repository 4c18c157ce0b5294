// SPDX-License-Identifier: MIT
// Mantiuk 2008, the tone-curve optimisation (paper section 5, eqs. 10-14).
//
// Unknowns: d_l >= 0, the rise of log10 display luminance across node interval l. For every
// non-empty statistics cell (background node i, contrast bin g, band f) the displayed response
// T(sum of d over the cell's intervals, S_display) should equal the scene's response
// T(e (x_to - x_from), S_scene), weighted by the cell's count (eq. 12). T is not linear in d, so
// the problem is solved as a sequence of QPs, each with T linearised around the current curve
// as K d with K = T(A d) / (A d) (section 5, "iterative solution"), until no d moves by more
// than a tenth of a node step. Constraint: sum d <= log10 of the display's dynamic range (eq. 13).

#include <algorithm>
#include <cmath>

#include "tmo/color_transfer.hpp"
#include "core/qp.hpp"
#include "tmo/mantiuk08_model.hpp"

namespace hdrtone::tmo::m08 {

namespace {

constexpr int interval_count = node_count - 1;
constexpr int max_iterations = 200;
constexpr double anchor_weight = 0.1;  // strength of white and framework rows, times the total

// One equation of the least-squares objective: the display contrast across node intervals
// [from, to) against the scene target, seen on `background` in `band`.
struct Row {
    int first_var, last_var;  // the unknowns it sums (contiguous after removing unused ones)
    int band;
    int background;  // node whose display luminance sets the display-side CSF
    double weight;   // N, relative to the total count
    double target;   // T(e (x_to - x_from), S_scene)
};

// Which intervals are unknowns: those some row uses, plus one for each run of unused intervals
// between used ones ("frameworks" of disconnected patches, joined by their own rows).
struct Variables {
    std::vector<int> of_interval;  // interval -> unknown, -1 when it has none
    std::vector<int> start;        // unknown -> its first interval
    std::vector<int> end;          // unknown -> one past its last interval
    int count = 0;
};

Variables make_variables(const std::vector<bool>& used, int lo, int hi) {
    Variables v;
    v.of_interval.assign(interval_count, -1);
    for (int l = lo; l <= hi; ++l) {
        if (!used[l] && l > lo && !used[l - 1]) continue;  // part of the previous unused run
        v.of_interval[l] = v.count++;
        v.start.push_back(l);
    }
    for (int k = 0; k < v.count; ++k) {
        int e = v.start[k] + 1;
        // An unused run extends to the next used interval; a used interval is only itself.
        if (!used[v.start[k]])
            while (e <= hi && !used[e]) ++e;
        v.end.push_back(e);
    }
    return v;
}

// The unknowns that cover intervals [from, to).
Row row_over(const Variables& v, int from, int to) {
    Row r{};
    r.first_var = -1;
    for (int l = from; l < to; ++l) {
        const int k = v.of_interval[l];
        if (k < 0) continue;
        if (r.first_var < 0) r.first_var = k;
        r.last_var = k;
    }
    return r;
}

// The curve y (log10 display luminance per node) for unknowns d: the top lands on the display
// peak; spare range (sum d below the dynamic range) raises the black level (section 5).
void curve_from(const std::vector<double>& d, const Variables& v, double log_black, double range,
                std::vector<double>& y) {
    double sum = 0;
    for (double x : d) sum += x;
    double level = log_black + std::max(0.0, range - sum);
    y.assign(node_count, level);
    for (int k = 0; k < v.count; ++k) {
        const int n = v.end[k] - v.start[k];
        for (int l = v.start[k]; l < v.end[k]; ++l) {
            y[l] = level + d[k] * (l - v.start[k]) / n;
        }
        level += d[k];
        y[v.end[k]] = level;
    }
    for (int i = (v.count ? v.end.back() : 0); i < node_count; ++i) y[i] = level;
}

// Mantiuk09 colour exponent for a log-log slope c (the shared s(c) of color_transfer.hpp),
// scaled by the user's saturation.
double colour_exponent(double slope, double saturation) {
    return saturation * mantiuk09_saturation(static_cast<float>(std::max(slope, 0.0)));
}

}  // namespace

ToneCurve optimise_tone_curve(const ConditionalDensity& c, const Mantiuk08Params& params) {
    const DisplayModel& display = params.display;
    const double log_black = std::log10(display.min_luminance());
    const double range = std::log10(display.max_luminance() / display.min_luminance());
    const double e = params.contrast;
    const int max_offset = (contrast_bins - 1) / 2;
    // pfstmo's loop stops one bin short of +max_offset (and of the last node).
    const int top_offset = c.skip_top_contrast_bin ? max_offset - 1 : max_offset;
    const int last_node = c.skip_top_contrast_bin ? node_count - 2 : node_count - 1;

    // Which intervals the cells use, and the image's node range.
    std::vector<bool> used(interval_count, false);
    int lo = interval_count, hi = -1;
    auto for_each_cell = [&](auto&& fn) {
        for (int f = 0; f < c.bands; ++f)
            for (int i = 0; i < node_count; ++i)
                for (int j = std::max(0, i - max_offset); j <= std::min(last_node, i + top_offset);
                     ++j)
                    if (j != i && c.at(i, j - i + max_offset, f) != 0) fn(f, i, j);
    };
    for_each_cell([&](int, int i, int j) {
        const int from = std::min(i, j), to = std::max(i, j);
        for (int l = from; l < to; ++l) used[l] = true;
        lo = std::min(lo, from);
        hi = std::max(hi, to - 1);
    });
    int white_node = -1;
    if (params.white_y && *params.white_y > 0) {
        const double w = std::log10(*params.white_y);
        white_node = 0;
        for (int i = interval_count - 1; i >= 0; --i)
            if (node_log_luminance(i) <= w) {
                white_node = i;
                break;
            }
        used[white_node] = true;
        lo = std::min(lo, white_node);
        hi = std::max(hi, white_node);
    }

    ToneCurve curve;
    curve.log_scene.resize(node_count);
    for (int i = 0; i < node_count; ++i) curve.log_scene[i] = node_log_luminance(i);
    if (hi < lo) {  // no contrast at all (empty image): everything at the display peak
        curve.log_display.assign(node_count, log_black + range);
        curve.saturation.assign(node_count, 1.0);
        return curve;
    }
    const Variables vars = make_variables(used, lo, hi);
    const int n = vars.count;

    // The rows (eq. 12), weights relative to the total count so the QP is well scaled.
    std::vector<double> scene_sensitivity(c.bands);
    for (int f = 0; f < c.bands; ++f)
        scene_sensitivity[f] = csf(band_frequency(f, c.pixels_per_degree), params.scene_adaptation);
    const double total = c.total > 0 ? c.total : 1.0;
    std::vector<Row> rows;
    for_each_cell([&](int f, int i, int j) {
        const int from = std::min(i, j), to = std::max(i, j);
        Row r = row_over(vars, from, to);
        r.band = f;
        r.background = i;
        r.weight = c.at(i, j - i + max_offset, f) / total;
        r.target = transducer(e * (node_log_luminance(to) - node_log_luminance(from)),
                              scene_sensitivity[f]);
        rows.push_back(r);
    });
    if (white_node >= 0) {  // everything above white collapses onto the peak: sum d = 0 there
        Row r = row_over(vars, white_node, interval_count);
        r.band = 0;
        r.background = white_node;
        r.weight = anchor_weight;
        r.target = 0;
        rows.push_back(r);
    }
    for (int k = 0; k < n; ++k) {  // frameworks: keep the scene contrast across an unused run
        if (used[vars.start[k]]) continue;
        const int from = vars.start[k], to = vars.end[k];
        Row r = row_over(vars, from, to);
        r.band = c.bands - 1;
        r.background = to;
        r.weight = anchor_weight;
        r.target = transducer(e * (node_log_luminance(to) - node_log_luminance(from)),
                              scene_sensitivity[c.bands - 1]);
        rows.push_back(r);
    }

    // Constraints: d >= 0 and -sum d >= -range.
    qp::Problem problem;
    problem.n = n;
    problem.C.assign(static_cast<std::size_t>(n + 1) * n, 0.0);
    problem.d.assign(n + 1, 0.0);
    for (int k = 0; k < n; ++k) {
        problem.C[static_cast<std::size_t>(k) * n + k] = 1;
        problem.C[static_cast<std::size_t>(n) * n + k] = -1;
    }
    problem.d[n] = -range;

    std::vector<double> d(n, range / n), y, prefix(n + 1);
    std::vector<double> display_sensitivity(static_cast<std::size_t>(c.bands) * node_count);
    // Per pair of (first, last) unknown: the summed weights N K^2 and N K B of its rows.
    std::vector<double> pair_h(static_cast<std::size_t>(n) * n),
        pair_f(static_cast<std::size_t>(n) * n);
    for (curve.iterations = 1; curve.iterations <= max_iterations; ++curve.iterations) {
        curve_from(d, vars, log_black, range, y);
        for (int f = 0; f < c.bands; ++f)
            for (int i = 0; i < node_count; ++i)
                display_sensitivity[static_cast<std::size_t>(f) * node_count + i] =
                    csf(band_frequency(f, c.pixels_per_degree), std::pow(10.0, y[i]));
        for (int k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + d[k];
        std::fill(pair_h.begin(), pair_h.end(), 0.0);
        std::fill(pair_f.begin(), pair_f.end(), 0.0);
        for (const Row& r : rows) {
            // K: the secant slope of the display transducer at the current contrast (eq. 14).
            const double contrast = prefix[r.last_var + 1] - prefix[r.first_var];
            const double s =
                display_sensitivity[static_cast<std::size_t>(r.band) * node_count + r.background];
            const double k = transducer(contrast, s) / (std::abs(contrast) < 1e-4 ? 1.0 : contrast);
            const std::size_t p = static_cast<std::size_t>(r.first_var) * n + r.last_var;
            pair_h[p] += r.weight * k * k;
            pair_f[p] += r.weight * k * r.target;
        }
        // H = (KA)' N (KA), f = -(KA)' N B: each pair adds to a square block / a segment.
        problem.Q.assign(static_cast<std::size_t>(n) * n, 0.0);
        problem.q.assign(n, 0.0);
        for (int a = 0; a < n; ++a)
            for (int b = a; b < n; ++b) {
                const double h = pair_h[static_cast<std::size_t>(a) * n + b];
                const double g = pair_f[static_cast<std::size_t>(a) * n + b];
                if (h == 0 && g == 0) continue;
                for (int i = a; i <= b; ++i) {
                    problem.q[i] -= g;
                    for (int j = a; j <= b; ++j)
                        problem.Q[static_cast<std::size_t>(i) * n + j] += h;
                }
            }
        const qp::Result solution = qp::solve(problem, {}, d);
        if (!solution.converged) break;  // keep the last good curve
        double change = 0;
        for (int k = 0; k < n; ++k) change = std::max(change, std::abs(solution.x[k] - d[k]));
        for (int k = 0; k < n; ++k) d[k] = std::max(0.0, solution.x[k]);
        if (change <= node_step / 10) break;
    }
    curve.iterations = std::min(curve.iterations, max_iterations);

    curve_from(d, vars, log_black, range, y);
    const double log_peak = log_black + range;
    for (double& v : y) v = std::clamp(v, log_black, log_peak);
    curve.log_display = y;
    curve.saturation.resize(node_count);
    for (int i = 0; i + 1 < node_count; ++i)
        curve.saturation[i] = colour_exponent((y[i + 1] - y[i]) / node_step, params.saturation);
    curve.saturation[node_count - 1] = curve.saturation[node_count - 2];
    curve.first_used = lo;
    curve.last_used = hi + 1;
    return curve;
}

}  // namespace hdrtone::tmo::m08
