// SPDX-License-Identifier: MIT
#pragma once
// Kim, Kautz, "Consistent Tone Reproduction", Proc. IASTED CGIM 2008. operators.md section
// 2.13. In natural-log luminance l = ln(L + 1e-6), with mean mu and range d0 = max l - min l:
//   k1 = ln(L_dmax / L_dmin) / d0,  w = exp(-(l - mu)^2 / (2 (d0 / c1)^2)),
//   k2 = (1 - k1) w + k1,           L_d = exp(c2 k2 (l - mu) + mu)      (eqs. 6-8)
// then L_d from its 1st to its 99th percentile is stretched to [0, 1] (clamped). Colour by
// plain ratio. Output: display-linear.

#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

struct KimKautz08Params {
    float c1 = 3.0f;  // width of the Gaussian fall-off: sigma = d0 / c1
    float c2 = 0.5f;  // overall compression: an 8-bit image's log range over the display's
};

// The display luminance range of eq. 6, cd/m^2 (fixed, as in Luminance HDR).
inline constexpr double kimkautz08_display_min = 0.3;
inline constexpr double kimkautz08_display_max = 300.0;
inline constexpr double kimkautz08_delta = 1e-6;

// Takes the image by value: pass std::move(image) to tone-map it in place.
Image kimkautz08(Image image, const KimKautz08Params& params = {});

}  // namespace hdrtone::tmo
