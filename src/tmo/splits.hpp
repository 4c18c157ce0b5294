// SPDX-License-Identifier: MIT
#pragma once
// The global operators split into statistics and a pointwise map (registry.hpp, StatsGatherer):
// one gatherer and one mapper factory per operator, defined next to the operator, which the
// registry entries and the operators' own functions (tmo::drago03, ...) both use.

#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "hdrtone/registry.hpp"
#include "hdrtone/tmo/basic.hpp"
#include "hdrtone/tmo/display_curves.hpp"
#include "hdrtone/tmo/drago03.hpp"
#include "hdrtone/tmo/ferwerda96.hpp"
#include "hdrtone/tmo/kimkautz08.hpp"
#include "hdrtone/tmo/mai11.hpp"
#include "hdrtone/tmo/mantiuk08.hpp"
#include "hdrtone/tmo/pattanaik00.hpp"
#include "hdrtone/tmo/reinhard02.hpp"
#include "hdrtone/tmo/reinhard05.hpp"
#include "hdrtone/tmo/vanhateren06.hpp"

namespace hdrtone::tmo {

// Runs a split on an image in memory: every pass of the gatherer over the image, then the map.
template <typename MakeMapper>
Image map_with_stats(Image image, std::unique_ptr<StatsGatherer> gatherer, MakeMapper make_mapper) {
    gatherer->add_rows(image);
    while (gatherer->next_pass()) gatherer->add_rows(image);
    make_mapper(gatherer->finish())->map_rows(image);
    return image;
}

// basic.cpp: the largest and the smallest finite channel value (equalize, gamma).
std::unique_ptr<StatsGatherer> value_range_gatherer();
std::unique_ptr<RowMapper> equalize_mapper(std::span<const double> stats, const EqualizeParams& params);
std::unique_ptr<RowMapper> gamma_mapper(std::span<const double> stats, const GammaParams& params);

// luminance_stats.cpp: LuminanceStats as {log_average, max, min_positive, mean}; with `scale`,
// of the pixels with every channel multiplied by it (an operator's --luminance-scale, applied
// in place before the statistics).
std::unique_ptr<StatsGatherer> luminance_gatherer(double delta, float scale = 1.0f);

// reinhard02.cpp: the luminance statistics; null with --auto-key (exact percentiles) or --local.
std::unique_ptr<StatsGatherer> reinhard02_gatherer(const Reinhard02Params& params);
std::unique_ptr<RowMapper> reinhard02_mapper(std::span<const double> stats, const Reinhard02Params& params);

// drago03.cpp
std::unique_ptr<StatsGatherer> drago03_gatherer();
std::unique_ptr<RowMapper> drago03_mapper(std::span<const double> stats, const Drago03Params& params);

// reinhard05.cpp: luminance statistics and channel means, then (a second pass) the range of
// the responses.
std::unique_ptr<StatsGatherer> reinhard05_gatherer(const Reinhard05Params& params);
std::unique_ptr<RowMapper> reinhard05_mapper(std::span<const double> stats, const Reinhard05Params& params);

// display_curves.cpp: reinhard-extended's white (the largest luminance unless given).
std::unique_ptr<StatsGatherer> reinhard_extended_gatherer(const ReinhardExtendedParams& params);
std::unique_ptr<RowMapper> reinhard_extended_mapper(std::span<const double> stats,
                                                    const ReinhardExtendedParams& params);

// mai11.cpp: the histogram of log10 luminance, Mai11Curve::bins counts.
std::unique_ptr<StatsGatherer> mai11_gatherer();
std::unique_ptr<RowMapper> mai11_mapper(std::span<const double> stats);

// kimkautz08.cpp: the mean, min and max of ln(L + 1e-6); then (histograms) the exact 1st and
// 99th percentiles of the curve's L_d: from the luminance kept in the first pass for images of
// up to keep_limit pixels (4 bytes a pixel; one pass), else in one or two more passes.
inline constexpr std::uint64_t kimkautz08_keep_limit = std::uint64_t{1} << 24;
std::unique_ptr<StatsGatherer> kimkautz08_gatherer(const KimKautz08Params& params,
                                                   std::uint64_t keep_limit = kimkautz08_keep_limit);
std::unique_ptr<RowMapper> kimkautz08_mapper(std::span<const double> stats, const KimKautz08Params& params);

// mantiuk08_split.cpp: two reads for the statistics (the smallest positive luminance, then the
// a-trous counts, in windows of rows), then the tone curve as its numbers: log10 display
// luminance at each of the 161 nodes, the colour exponent at each, the first and last node
// used, the optimisation's iterations. The map reads only the display.
inline constexpr std::size_t mantiuk08_stat_count = 2 * 161 + 3;
std::unique_ptr<StatsGatherer> mantiuk08_gatherer(const Mantiuk08Params& params, int width, int height);
std::unique_ptr<RowMapper> mantiuk08_mapper(std::span<const double> stats, const DisplayModel& display);

// vanhateren06.cpp: the luminance statistics (delta 0; the map reads max and min_positive).
std::unique_ptr<StatsGatherer> vanhateren06_gatherer();
std::unique_ptr<RowMapper> vanhateren06_mapper(std::span<const double> stats, const VanHateren06Params& params);

// ferwerda96.cpp: the luminance statistics after --luminance-scale (delta 1e-4; the map reads
// the log-average).
std::unique_ptr<StatsGatherer> ferwerda96_gatherer(const Ferwerda96Params& params);
std::unique_ptr<RowMapper> ferwerda96_mapper(std::span<const double> stats, const Ferwerda96Params& params);

// pattanaik00.cpp, global mode: the luminance statistics after --luminance-scale (delta
// 1e-4); null with --local.
std::unique_ptr<StatsGatherer> pattanaik00_gatherer(const Pattanaik00Params& params);
std::unique_ptr<RowMapper> pattanaik00_mapper(std::span<const double> stats, const Pattanaik00Params& params);

}  // namespace hdrtone::tmo
