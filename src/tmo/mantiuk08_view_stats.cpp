// SPDX-License-Identifier: MIT
// Mantiuk 2008's statistics of every band, for the viewer (see mantiuk08_view_stats.hpp).

#include "tmo/mantiuk08_view_stats.hpp"

namespace hdrtone::tmo::m08 {

namespace {

// Pixels per degree at which band_count stops at its own limit, not at 3 cycles/degree.
constexpr double all_bands_ppd = 1e6;

}  // namespace

int max_band_count() { return band_count(all_bands_ppd); }

ConditionalDensity conditional_density_all_bands(const Image& image, bool pfstmo_statistics) {
    return conditional_density(image, all_bands_ppd, pfstmo_statistics);
}

}  // namespace hdrtone::tmo::m08
