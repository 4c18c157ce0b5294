// SPDX-License-Identifier: MIT
// hdrtone_m06_evidence: a bench-only experiment on mantiuk06's contrast equalisation against
// pfstmo_mantiuk06 -e (bench/results/2026-12-18_mantiuk06_equalization_pfstmo_bug.md). Not part of the
// library or the CLI.
//
//   hdrtone_m06_evidence IN.hdr [--targets paper|pfstmo|pfstmo-border] [--solver ours|plain-cg]
//                        [--itmax N] [--tol T] [--factor F] [--mean-free 0|1] [--out OUT.pfm]
//                        [--at PICTURE.pfm]...
//
// It builds the equalised targets the way pfstmo 2.2.0 (src/tmo/mantiuk06/contrast_domain.cpp)
// builds them, on the library's pyramid, transducer and least-squares system (m06::make_system,
// m06::apply), and solves:
//  - targets: the responses R = T(G) / T_ref (pfstmo's 0-1 scale) through a 107-node piecewise
//    linear W <-> R table regenerated from our transducer at pfstmo's nodes (R = j / 106); each
//    level's (R_x, R_y) rescaled to factor * rank / N (rank by a full sort of all levels'
//    magnitudes, as pfstmo's qsort) and back to G through the same table. `paper` leaves a zero
//    magnitude at zero (the paper's formula: a zero vector keeps direction and size 0).
//    `pfstmo` reproduces what pfstmo computes there: scale = factor * cdf / 0 = inf or NaN,
//    R_x * scale = 0 * inf = NaN, and its inverse table look-up, whose comparisons are all false
//    for NaN, returns the table's top W = 10510: G = +log10(10511) = +4.02 decades in both
//    directions. Every level's last-column / last-row corner has a zero magnitude (both of its
//    gradients are the missing edge beyond the border), as has any flat 2x1 patch. pfstmo's
//    divergence, unlike its A, includes the missing edges (its x and y differences at the last
//    column / row take G there as is), so b gets w(4.02) * 4.02 = 49 per missing edge at each
//    level's corner, copied up to every level-0 pixel under it: a part of b along the constants,
//    A's null space, that no solver can reduce. This tool adds those terms to b in `pfstmo` mode
//    (and leaves b's mean in, as pfstmo does). `pfstmo-border` does so only for the magnitudes at
//    a missing edge (last column / row), leaving the zero ones inside the border at 0: which of
//    the two parts moves the picture.
//  - solver `ours`: m06::solve (the multilevel-preconditioned CG of the product) from the
//    input log luminance; `plain-cg`: pfstmo's lincg as it runs: unpreconditioned CG from the
//    input log10 luminance, stopping on the recursive residual sqrt(r.r / b.b) < tol or itmax,
//    keeping the best iterate when r.r grows, and restarting from it after more than 3 growing
//    steps in a row.
//  - output (--out): pfstmo's renormalisation (0.1 / 99.9 percentiles to 2.3 decades) and colour
//    (C / Y)^0.8 * Y_d, linear RGB.
//  - --mean-free 1: b's mean removed (pfstmo mode: what pfstmo's b would be without its part
//    along the constants; m06::solve always works on a mean-free b).
//  - --at P.pfm (repeatable): the relative residual ||b - A x|| / ||b|| of this system at a
//    picture's log10 luminance x = s log10(Y_P) + c, with the scale s that minimises it (a lower
//    bound over every scale and offset: A's null space is the constants); also the floor
//    ||b's mean|| / ||b|| that no x goes below.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "hdrtone/color.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "tmo/mantiuk06_model.hpp"

namespace {

using namespace hdrtone;
using tmo::m06::Plane;

// pfstmo's 107-node W <-> R table, regenerated from our transducer: R_j = j / 106 in units of
// T_ref = T(W = 10510.08), W_j = 10^(T^-1(R_j T_ref)) - 1.
struct ResponseTable {
    static constexpr int nodes = 107;
    std::vector<double> w, r;
    ResponseTable() : w(nodes), r(nodes) {
        const double t_ref = tmo::m06::transducer_reference_max();
        for (int j = 0; j < nodes; ++j) {
            r[static_cast<std::size_t>(j)] = static_cast<double>(j) / (nodes - 1);
            w[static_cast<std::size_t>(j)] =
                j == 0 ? 0.0 : std::pow(10.0, tmo::m06::inverse_transducer(r[static_cast<std::size_t>(j)] * t_ref)) - 1.0;
        }
    }
    // Piecewise linear from `in` to `out`, clamped to the ends, as pfstmo's lookup_table.
    static double lookup(const std::vector<double>& in, const std::vector<double>& out, double v) {
        if (v <= in.front()) return out.front();
        const auto it = std::upper_bound(in.begin(), in.end(), v);
        if (it == in.end()) return out.back();
        const std::size_t j = static_cast<std::size_t>(it - in.begin());
        return out[j - 1] + (out[j] - out[j - 1]) * (v - in[j - 1]) / (in[j] - in[j - 1]);
    }
    double to_r(double g) const {  // log10 contrast -> response (0-1 scale), odd
        const double v = lookup(w, r, std::pow(10.0, std::abs(g)) - 1.0);
        return g < 0 ? -v : v;
    }
    double to_g(double rv) const {
        const double v = std::log10(1.0 + lookup(r, w, std::abs(rv)));
        return rv < 0 ? -v : v;
    }
};

// Weighted least squares weight of a target contrast (section 5.1 of the paper).
double weight(double g) { return 1.0 / (0.038737 * std::pow(std::max(0.001, std::abs(g)), 0.537756)); }

struct Setup {
    int width = 0, height = 0;
    Plane x0;                      // input log10 luminance (level 0)
    std::vector<float> chroma;     // C / Y per channel (clipped as pfstmo), for the output
    tmo::m06::System sys;
    Plane b;                       // right-hand side the solver uses (pfstmo's in `pfstmo` mode)
    std::size_t zero_magnitudes = 0, zero_magnitudes_inside = 0;
};

enum class Targets { paper, pfstmo, pfstmo_border };

Setup build(const Image& img, Targets targets, float factor) {
    Setup s;
    s.width = img.width();
    s.height = img.height();
    const std::size_t n = img.pixel_count();
    const std::span<const float> v = img.values();
    float y_max = 0;
    std::vector<float> lum(n);
    for (std::size_t i = 0; i < n; ++i) {
        lum[i] = luminance(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
        y_max = std::max(y_max, lum[i]);
    }
    const float clip = 1e-7f * y_max;
    s.chroma.resize(3 * n);
    const tmo::m06::Layout layout = tmo::m06::make_layout(s.width, s.height);
    Plane pyr(layout.total), gx(layout.total), gy(layout.total);
    for (std::size_t i = 0; i < n; ++i) {
        const float y = std::max(lum[i], clip);
        for (int c = 0; c < 3; ++c) s.chroma[3 * i + c] = std::max(v[3 * i + c], clip) / y;
        pyr[i] = std::log10(y);
    }
    s.x0.assign(pyr.begin(), pyr.begin() + static_cast<long>(n));
    tmo::m06::build_pyramid(pyr, layout);
    for (const tmo::m06::LevelSize& l : layout.levels)
        tmo::m06::gradients(std::span<const float>(pyr).subspan(l.offset, l.size()), l,
                            std::span<float>(gx).subspan(l.offset, l.size()),
                            std::span<float>(gy).subspan(l.offset, l.size()));
    // To responses and their magnitudes; the rank of each magnitude among all of them.
    const ResponseTable table;
    std::vector<float> mag(layout.total);
    for (std::size_t i = 0; i < layout.total; ++i) {
        gx[i] = static_cast<float>(table.to_r(gx[i]));
        gy[i] = static_cast<float>(table.to_r(gy[i]));
        mag[i] = std::sqrt(gx[i] * gx[i] + gy[i] * gy[i]);
    }
    std::vector<std::uint32_t> order(layout.total);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return mag[a] < mag[b]; });
    std::vector<float> cdf(layout.total);
    for (std::size_t k = 0; k < order.size(); ++k) cdf[order[k]] = static_cast<float>(k) / static_cast<float>(layout.total);
    const double g_top = std::log10(1.0 + table.w.back());
    // Targets, weights (times the level-0 area of the cell, as in m06) and, for the missing edges
    // pfstmo's divergence takes, the extra right-hand side per level.
    Plane wx(layout.total), wy(layout.total), ghost(layout.total, 0.0f);
    for (const tmo::m06::LevelSize& l : layout.levels)
        for (int y = 0; y < l.height; ++y)
            for (int x = 0; x < l.width; ++x) {
                const std::size_t i = l.offset + static_cast<std::size_t>(y) * l.width + x;
                double tx, ty;
                if (mag[i] > 0) {
                    const double scale = factor * cdf[i] / mag[i];
                    tx = table.to_g(gx[i] * scale);
                    ty = table.to_g(gy[i] * scale);
                } else {
                    const bool inside = x + 1 < l.width && y + 1 < l.height;
                    const bool nan = targets == Targets::pfstmo || (targets == Targets::pfstmo_border && !inside);
                    tx = ty = nan ? g_top : 0.0;
                    ++s.zero_magnitudes;
                    if (inside) ++s.zero_magnitudes_inside;
                }
                const double area = static_cast<double>(l.cols[static_cast<std::size_t>(x)]) * l.rows[static_cast<std::size_t>(y)];
                gx[i] = static_cast<float>(tx);
                gy[i] = static_cast<float>(ty);
                wx[i] = static_cast<float>(weight(tx) * area);
                wy[i] = static_cast<float>(weight(ty) * area);
                // Our sign: b = sum_k D_k^T grad^T W G, grad^T p = p(i-1) - p(i) + ...: the missing
                // x edge at the last column adds -w G there, the missing y edge likewise.
                float extra = 0;
                if (x + 1 == l.width) extra -= wx[i] * gx[i];
                if (y + 1 == l.height) extra -= wy[i] * gy[i];
                ghost[i] = extra;
            }
    // Fold the extra terms down to level 0 (D^T per level, from the coarsest).
    for (std::size_t k = layout.levels.size() - 1; k >= 1; --k)
        tmo::m06::add_downsample_transpose(
            std::span<const float>(ghost).subspan(layout.levels[k].offset, layout.levels[k].size()), layout.levels[k],
            std::span<float>(ghost).subspan(layout.levels[k - 1].offset, layout.levels[k - 1].size()),
            layout.levels[k - 1]);
    s.sys = tmo::m06::make_system(layout, std::move(gx), std::move(gy), std::move(wx), std::move(wy));
    s.b = s.sys.b;
    if (targets != Targets::paper)
        for (std::size_t i = 0; i < n; ++i) s.b[i] += ghost[i];
    return s;
}

double dot(const Setup& s, std::span<const float> a, std::span<const float> b) {
    return tmo::m06::dot(a, b, s.width, s.height);
}

// pfstmo's lincg, on our A (its A and b are ours negated: the same iterates).
struct CgReport {
    int iterations = 0, restarts = 0;
    double reported = 0;  // sqrt(r.r / b.b) of the recursive residual, as pfstmo prints it
};
CgReport plain_cg(const Setup& s, std::span<float> x, int itmax, double tol) {
    const std::size_t n = x.size();
    Plane r(n), p(n), ap(n), x_save(n), scratch;
    const std::span<const float> b(s.b);
    const double bb = dot(s, b, b), tol2 = tol * tol;
    const auto residual = [&] {
        tmo::m06::apply(s.sys, x, ap, scratch);
        for (std::size_t i = 0; i < n; ++i) r[i] = b[i] - ap[i];
        return dot(s, r, r);
    };
    double rr = residual();
    std::copy(r.begin(), r.end(), p.begin());
    double saved = rr;
    std::copy(x.begin(), x.end(), x_save.begin());
    int backwards = 0;
    CgReport rep;
    for (; rep.iterations < itmax; ++rep.iterations) {
        const double pap = tmo::m06::apply(s.sys, p, ap, scratch);
        const double alpha = rr / pap;
        for (std::size_t i = 0; i < n; ++i) r[i] -= static_cast<float>(alpha) * ap[i];
        const double old = rr;
        rr = dot(s, r, r);
        if (rr > old) {
            if (backwards == 0 && old < saved) {
                saved = old;
                std::copy(x.begin(), x.end(), x_save.begin());
            }
            ++backwards;
        } else {
            backwards = 0;
        }
        for (std::size_t i = 0; i < n; ++i) x[i] += static_cast<float>(alpha) * p[i];
        if (rr / bb < tol2) break;
        if (backwards > 3) {
            backwards = 0;
            ++rep.restarts;
            std::copy(x_save.begin(), x_save.end(), x.begin());
            rr = residual();
            saved = rr;
            std::copy(r.begin(), r.end(), p.begin());
        } else {
            const double beta = rr / old;
            for (std::size_t i = 0; i < n; ++i) p[i] = r[i] + static_cast<float>(beta) * p[i];
        }
    }
    if (rr > saved) {
        rr = saved;
        std::copy(x_save.begin(), x_save.end(), x.begin());
    }
    rep.reported = std::sqrt(rr / bb);
    return rep;
}

// ||b - A x|| / ||b|| at x = scale y + c, minimised over the scale (the offset does not matter).
struct AtPicture {
    double residual = 0, scale = 0;
};
AtPicture residual_at(const Setup& s, std::span<const float> y) {
    Plane ay(y.size()), scratch;
    tmo::m06::apply(s.sys, y, ay, scratch);
    const std::span<const float> b(s.b);
    const double bb = dot(s, b, b), ab = dot(s, ay, b), aa = dot(s, ay, ay);
    const double scale = aa > 0 ? ab / aa : 0;
    return {std::sqrt(std::max(0.0, bb - 2 * scale * ab + scale * scale * aa) / bb), scale};
}

double true_residual(const Setup& s, std::span<const float> x) {
    Plane ax(x.size()), scratch;
    tmo::m06::apply(s.sys, x, ax, scratch);
    const std::span<const float> b(s.b);
    double rr = 0;
    for (std::size_t i = 0; i < x.size(); ++i) rr += (static_cast<double>(b[i]) - ax[i]) * (b[i] - ax[i]);
    return std::sqrt(rr / dot(s, b, b));
}

// Interpolated percentile of a copy of v (p in [0, 1]).
float percentile(std::span<const float> v, double p) {
    std::vector<float> t(v.begin(), v.end());
    std::sort(t.begin(), t.end());
    const double pos = p * static_cast<double>(t.size() - 1);
    const std::size_t i = static_cast<std::size_t>(pos);
    const double f = pos - static_cast<double>(i);
    return static_cast<float>(t[i] + f * (t[std::min(i + 1, t.size() - 1)] - t[i]));
}

void write_picture(const Setup& s, std::span<const float> x, const char* path) {
    const float lo = percentile(x, 0.001), hi = percentile(x, 0.999);
    Image out(s.width, s.height);
    std::span<float> o = out.values();
    for (std::size_t i = 0; i < x.size(); ++i) {
        const float yd = std::pow(10.0f, (x[i] - lo) / (hi - lo) * 2.3f - 2.3f);
        for (int c = 0; c < 3; ++c) o[3 * i + c] = std::pow(s.chroma[3 * i + c], 0.8f) * yd;
    }
    write_image(path, out);
}

std::vector<float> log_luminance_of(const char* path) {
    const Image img = read_image(path).image;
    const std::span<const float> v = img.values();
    std::vector<float> y(img.pixel_count());
    for (std::size_t i = 0; i < y.size(); ++i)
        y[i] = std::log10(std::max(1e-30f, luminance(v[3 * i], v[3 * i + 1], v[3 * i + 2])));
    return y;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr,
                     "usage: hdrtone_m06_evidence IN.hdr [--targets paper|pfstmo|pfstmo-border] [--solver ours|plain-cg] "
                     "[--itmax N] [--tol T] [--factor F] [--mean-free 0|1] [--out OUT.pfm] [--at PICTURE.pfm]...\n");
        return 2;
    }
    Targets targets = Targets::pfstmo;
    bool ours = false, mean_free = false;
    int itmax = 200;
    double tol = 1e-3;
    float factor = 0.1f;
    const char* out = nullptr;
    std::vector<const char*> at;
    if (argc % 2 != 0) {
        std::fprintf(stderr, "every option takes a value\n");
        return 2;
    }
    for (int i = 2; i + 1 < argc; i += 2) {
        const std::string k = argv[i];
        const char* val = argv[i + 1];
        if (k == "--targets")
            targets = std::strcmp(val, "paper") == 0    ? Targets::paper
                      : std::strcmp(val, "pfstmo") == 0 ? Targets::pfstmo
                                                        : Targets::pfstmo_border;
        else if (k == "--solver") ours = std::strcmp(val, "ours") == 0;
        else if (k == "--itmax") itmax = std::atoi(val);
        else if (k == "--tol") tol = std::atof(val);
        else if (k == "--factor") factor = static_cast<float>(std::atof(val));
        else if (k == "--mean-free") mean_free = std::atoi(val) != 0;
        else if (k == "--out") out = val;
        else if (k == "--at") at.push_back(val);
        else {
            std::fprintf(stderr, "unknown option %s\n", argv[i]);
            return 2;
        }
    }
    try {
        const Image img = read_image(argv[1]).image;
        Setup s = build(img, targets, factor);
        double mean = 0;
        for (float v : s.b) mean += v;
        mean /= static_cast<double>(s.b.size());
        const std::span<const float> b(s.b);
        const double bb = dot(s, b, b);
        if (mean_free) {
            for (float& v : s.b) v -= static_cast<float>(mean);
            std::printf("b's mean removed\n");
        }
        std::printf("targets %s: zero magnitudes %zu (inside the border %zu); ||b|| %.6g, floor ||mean(b)|| / ||b|| %.4f\n",
                    targets == Targets::paper ? "paper" : targets == Targets::pfstmo ? "pfstmo" : "pfstmo-border", s.zero_magnitudes, s.zero_magnitudes_inside, std::sqrt(bb),
                    std::abs(mean) * std::sqrt(static_cast<double>(s.b.size()) / bb));
        for (const char* p : at) {
            const std::vector<float> y = log_luminance_of(p);
            const AtPicture r = residual_at(s, y);
            std::printf("at %s: relative residual %.4f (best scale %.4f)\n", p, r.residual, r.scale);
        }
        if (out) {
            std::vector<float> x(s.x0.begin(), s.x0.end());
            if (ours) {
                // m06::solve works on the system's own b, which must be mean-free.
                s.sys.b = s.b;
                for (float& v : s.sys.b) v -= static_cast<float>(mean_free ? 0.0 : mean);
                const tmo::m06::SolveReport rep = tmo::m06::solve(s.sys, x, tol, itmax);
                std::printf("solver ours: %d iterations, relative residual %.3g (own b), %.4f (this b)\n",
                            rep.iterations, rep.relative_residual, true_residual(s, x));
            } else {
                const CgReport rep = plain_cg(s, x, itmax, tol);
                std::printf("solver plain-cg: %d iterations, %d restarts, reported error %.6f, true %.6f\n",
                            rep.iterations, rep.restarts, rep.reported, true_residual(s, x));
            }
            write_picture(s, x, out);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hdrtone_m06_evidence: %s\n", e.what());
        return 1;
    }
    return 0;
}
