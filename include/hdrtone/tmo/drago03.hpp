// SPDX-License-Identifier: MIT
#pragma once
// Drago, Myszkowski, Annen, Chiba, "Adaptive Logarithmic Mapping for Displaying High Contrast
// Scenes", Computer Graphics Forum 22(3), 2003 (Eurographics). operators.md section 2.3.
// Output: display-linear; the brightest pixel maps to 1 (L_dmax = 100 cd/m^2).

#include <span>
#include <vector>

#include "hdrtone/tmo/color_params.hpp"
#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

struct Drago03Params {
    float bias = 0.85f;  // b of the bias power function; lower is brighter
    ColorParams color{};
};

// The luminance kernel: maps a luminance plane (non-negative, true Rec.709 luminance) to
// display luminance in place. `contrast`, when not null, receives the log-log slope of the
// curve at each pixel.
void drago03_luminance(std::span<float> lum, int width, int height, const Drago03Params& params,
                       std::vector<float>* contrast = nullptr);

// Takes the image by value: pass std::move(image) to tone-map it in place.
Image drago03(Image image, const Drago03Params& params = {});

}  // namespace hdrtone::tmo
