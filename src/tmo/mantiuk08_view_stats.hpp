// SPDX-License-Identifier: MIT
#pragma once
// Mantiuk 2008's statistics for the viewer (hdrtone view), which solves the tone curve in the
// page for any parameters: the conditional contrast counts of every band that a viewing
// geometry can ask for. A band's counts do not depend on the pixels per degree (band f always
// filters with taps 2^f pixels apart); the pixels per degree only decide how many bands the curve
// uses (band_count) and their frequencies (the CSF), and the display, contrast, saturation,
// white and scene adaptation enter the curve's optimisation only. What does change them: the
// exposure (the pixels) and --pfstmo-statistics.

#include "tmo/mantiuk08_model.hpp"

namespace hdrtone::tmo::m08 {

// The most bands band_count gives (at a large pixels per degree).
int max_band_count();

// conditional_density(image, ppd, pfstmo_statistics) for the max_band_count() bands; its
// `total` is of all of them (a curve over fewer bands sums its own).
ConditionalDensity conditional_density_all_bands(const Image& image, bool pfstmo_statistics);

}  // namespace hdrtone::tmo::m08
