// SPDX-License-Identifier: MIT
#pragma once
// Internal pieces of lischinski06, exposed for the tests: the zone targets, the system and the
// solve, so that the tests can check the solver against a dense direct solve of the same
// equations and the residual of the output.

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "core/fast_math.hpp"
#include "core/grid_pcg.hpp"
#include "hdrtone/tmo/lischinski06.hpp"

namespace hdrtone::tmo {

struct ZonePlan {
    double log2_min = 0;  // log2 L_min (1st percentile of the positive luminances)
    double log2_max = 0;  // log2 L_max (99th percentile)
    int zone_count = 0;   // zones 0 .. zone_count - 1
    std::vector<double> log2_representative;  // log2 R_z; NaN for an empty zone
    std::vector<double> target;               // g_z in stops; NaN for an empty zone
    ZoneTargets mode = ZoneTargets::interpolated;
    bool valid = false;  // false: no positive luminance, the exposure is 0
    float floor = 1.0f;  // the smallest positive luminance (LogLuminance's floor)
    // The non-empty zones' (log2 R_z, g_z), increasing: what target_of interpolates between
    // (filled by lischinski06_zones with the two vectors above).
    std::vector<double> knot_l, knot_g;
    // knot_slope[i]: (knot_g[i] - knot_g[i - 1]) / (knot_l[i] - knot_l[i - 1]), i >= 1.
    std::vector<double> knot_slope;
    // knot_segment[t]: the segment (knot_l[i - 1], knot_l[i]) holding l when
    // t = floor((l - knot_l[0]) * 1024) (the histogram's bins per stop), so that target_of
    // needs no search.
    std::vector<std::uint32_t> knot_segment;

    // The zone of a pixel of log2 luminance l (l = -inf for L = 0).
    int zone(double l) const;
    // g_p for a pixel of log2 luminance l.
    float target_of(double l) const;
};

// The log2 luminance the affinities see: L below the smallest positive value takes it.
struct LogLuminance {
    float floor = 0;  // smallest positive luminance
    // fast_log2: within 3 ulp of log2, inline and branch-free, so that the per-row loops over
    // it vectorise.
    float operator()(float l) const { return fast_log2(std::max(l, floor)); }
};

ZonePlan lischinski06_zones(std::span<const float> lum, int width, int height,
                            const Lischinski06Params& p);

// The side of the square blocks the system is solved on: 1 when the image has at most
// p.solve_pixels pixels, else the smallest factor whose grid has at most that many.
int lischinski06_factor(int width, int height, const Lischinski06Params& p);

// The system (w I + lambda L_g) e = w g of the header (factor 1), or for factor f > 1 its
// Galerkin restriction P^T A P, P^T b to exposure maps constant on f x f blocks (the best such
// map in the energy norm): data w * (pixels of the block), b the sum of w g over the block,
// and as the coupling of two blocks the sum of the f fine couplings across their common side.
// Measured on mpi_atrium_3 with 4x4 blocks: 0.105 stops from the full-resolution result on
// average. Taking the mean of the f couplings instead (the same energy rediscretised on the
// blocks) comes closer (0.058) but brought back a dark ring next to a synthetic sun (0.17
// stops against 0.04: tests/tmo/lischinski06_test.cpp), so the Galerkin form stays.
// b and the blocks' mean log2 luminance (factor > 1 only) when asked.
GridSystem lischinski06_system(std::span<const float> lum, int width, int height,
                               const Lischinski06Params& p, const ZonePlan& plan, int factor,
                               std::vector<double>* b, Plane* mean_logl = nullptr);

// The solve: the exposure on the solve grid (width x height, f x f blocks; the image itself
// for factor 1), in double as grid_pcg leaves it, and the solver's report.
struct Lischinski06Solve {
    ZonePlan plan;
    int factor = 1;
    int width = 0, height = 0;
    std::vector<double> exposure;  // empty when the image has no positive luminance
    Plane mean_logl;               // per block, factor > 1 only
    PcgResult result;
};
Lischinski06Solve lischinski06_solve(std::span<const float> lum, int width, int height,
                                     const Lischinski06Params& p);

// The exposure map e (stops) of every pixel: the solve, then (factor > 1) the joint bilateral
// upsampling.
std::vector<float> lischinski06_exposure(std::span<const float> lum, int width, int height,
                                         const Lischinski06Params& p);

}  // namespace hdrtone::tmo
