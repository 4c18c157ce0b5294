// SPDX-License-Identifier: MIT
#pragma once
// Deterministic reductions over a luminance plane, shared by the luminance operators.

#include <span>
#include <vector>

#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

struct LuminanceStats {
    double log_average = 0;  // exp(mean(ln(delta + L)))
    double max = 0;
    double min_positive = 0;  // 0 when no value is positive
    double mean = 0;
};

// Over a width x height plane; chunk partials combined in order, identical for every thread
// count. `delta` is the operator's own log-average offset (operators.md section 0.4).
LuminanceStats luminance_stats(std::span<const float> lum, int width, int height, double delta);
// The same over the luminance of an image's pixels (pixel_luminance), without a plane.
LuminanceStats luminance_stats(const Image& image, double delta);
// The statistics as named numbers (registry.hpp, StatSpec): {log_average, max, min_positive,
// mean}, and back; luminance_stat_specs names them.
std::vector<double> luminance_stats_vector(const LuminanceStats& stats);
LuminanceStats luminance_stats_from(std::span<const double> stats);

// Only the largest pixel luminance (0 for an empty image): no logarithms.
float max_luminance(const Image& image);

}  // namespace hdrtone::tmo
