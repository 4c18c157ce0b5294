// SPDX-License-Identifier: MIT
#pragma once
// Deterministic reductions over a luminance plane, shared by the luminance operators.

#include <span>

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
// Only the largest pixel luminance (0 for an empty image): no logarithms.
float max_luminance(const Image& image);

}  // namespace hdrtone::tmo
