// SPDX-License-Identifier: MIT
#pragma once
// Internal to the Mantiuk 2008 statistics, written once for the whole-image computation
// (conditional_density, mantiuk08_stats.cpp) and the row pipeline (DensityRows,
// mantiuk08_stats_rows.cpp), so that both give the same bits: the a-trous filter and the
// counting, one row at a time. Defined in mantiuk08_stats.cpp.

#include <cstdint>
#include <functional>
#include <vector>

#include "tmo/mantiuk08_model.hpp"

namespace hdrtone::tmo::m08::atrous {

// Mirror boundary without repeating the edge pixel: -1 -> 1, n -> n - 2. Loops for taps
// further than the image is wide (small images, coarse bands).
int mirror(int i, int n);

// The smallest luminance of the `width` RGB pixels at `rgb` that is positive and below `m`
// (else m).
float smallest_positive(const float* rgb, int width, float m);

// log10 of the luminance of `width` RGB pixels, raised to floor_value (NaN too) and capped at
// luminance_ceiling.
void log_luminance_row(const float* rgb, float* dst, int width, float floor_value);

// One row filtered along the row with the 5-tap kernel at tap spacing `step`.
void filter_row(const float* src, float* dst, int width, int step);

// One output row of the filter along the columns: rows[k] is the row-filtered row at
// y + (k - 2) step (mirrored).
void filter_column(const float* const rows[5], float* dst, int width);

// Counts the pixels of one row of band-pass contrast (high - low) and background (low) into
// `counts` (contrast_bins x node_count, x fastest).
void count_row(const float* high, const float* low, int width, bool pfstmo_statistics,
               std::uint32_t* counts);

// The counts of rows [0, rows) of a band `width` pixels wide, in parallel: count(y, counts)
// counts row y into `counts` (count_row). Integer counts per row chunk, summed: exact.
std::vector<std::uint32_t> count_rows(int rows, int width,
                                      const std::function<void(int y, std::uint32_t* counts)>& count);

// After band f's counts are in `density`: the smallest contrast for flat backgrounds (every
// background with pfstmo_statistics), and the band's part of density.total.
void finish_band(ConditionalDensity& density, int f);

}  // namespace hdrtone::tmo::m08::atrous
