// SPDX-License-Identifier: MIT
#pragma once
// Whole-image statistics, as `hdrtone info` prints them.

#include <array>
#include <cstdint>

#include "hdrtone/image.hpp"

namespace hdrtone {

struct ChannelStats {
    double min = 0, max = 0, mean = 0;  // over finite values only
};

struct ImageStats {
    std::array<ChannelStats, 3> channels;  // R, G, B
    double max_value = 0;                  // largest finite channel value
    double min_luminance = 0, max_luminance = 0;
    double min_positive_luminance = 0;     // 0 when no pixel has Y > 0
    double log_average_luminance = 0;      // exp(mean(ln(1e-6 + Y)))
    double dynamic_range_stops = 0;        // log2(max Y / min positive Y)
    double dynamic_range_decades = 0;      // log10 of the same ratio
    std::uint64_t zero_values = 0, negative_values = 0, nonfinite_values = 0;
};

ImageStats compute_stats(const Image& image);

// The largest finite channel value (0 for an empty image), and the smallest.
float max_value(const Image& image);
float min_value(const Image& image);

}  // namespace hdrtone
