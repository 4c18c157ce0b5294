// SPDX-License-Identifier: MIT
#pragma once
// Mai, Mansour, Mantiuk, Nasiopoulos, Ward, Heidrich, "Optimizing a Tone Curve for
// Backward-Compatible High Dynamic Range Image and Video Compression", IEEE TIP 20(6), 2011.
// operators.md section 2.11. The tone curve that minimises the expected squared error of an
// 8-bit encoding for the image's histogram of log10 luminance: piecewise linear in log10 with
// the closed-form slope s_k = p_k^(1/3) / (delta sum_j p_j^(1/3)) on each bin (eq. 17), so
// it rises from 0 to 1 over the histogram's range. Applied per channel, as pfstmo does.
// Output: display-encoded [0, 1] (the curve is meant to feed an 8-bit codec as it is).

#include <vector>

#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

struct Mai11Params {};  // the operator has no parameters

// The curve v(log10 x): nodes at the bin edges log_min + i delta, i = 0 .. bins.
struct Mai11Curve {
    static constexpr double log_min = -6.0;   // log10 of the histogram's lower end
    static constexpr double delta = 0.1;      // bin width in decades
    static constexpr int bins = 150;          // up to log10 = 9; values outside are not counted
    static constexpr float floor_value = 1e-5f;  // smaller values count as 1e-5 (log10 -5)
    std::vector<float> nodes;                 // bins + 1 values, nodes[0] = 0, nodes[bins] = 1

    float operator()(float value) const;      // v(log10 max(value, floor_value)), in [0, 1]
};

// The curve for a histogram of log10 luminance: counts[k] pixels in [log_min + k delta,
// log_min + (k + 1) delta). An empty histogram gives the straight line from 0 to 1.
Mai11Curve mai11_curve(const std::vector<double>& counts);
// The histogram of an image's Rec.709 luminance (pixel_luminance), bins as above.
std::vector<double> mai11_histogram(const Image& image);

// Takes the image by value: pass std::move(image) to tone-map it in place.
Image mai11(Image image, const Mai11Params& params = {});

}  // namespace hdrtone::tmo
