// SPDX-License-Identifier: MIT
#pragma once
// The five operators of the assignment (section 2), per channel. max is the largest channel
// value of the image. Results are display values: they are written to LDR files as they are.
// NaN and negative inputs count as 0, +inf as the largest value: outputs are always finite.

#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

struct EqualizeParams {
    bool from_min = false;  // map [min, max] instead of [0, max]
};
struct EqualizeClampParams {
    float value = 1.0f;  // V > 0: values above V become 1
};
struct GammaParams {
    float gamma = 2.2f;  // G > 0; 2.2 brightens
};
struct ClampGammaParams {
    float value = 1.0f;
    float gamma = 2.2f;
};

// v' = min(v, 1)
Image clamp(Image image);
// v' = v / max  (from_min: (v - min) / (max - min))
Image equalize(Image image, const EqualizeParams& params = {});
// v' = min(v, V) / V
Image equalize_clamp(Image image, const EqualizeClampParams& params = {});
// v' = (v / max)^(1/G)
Image gamma(Image image, const GammaParams& params = {});
// v' = (min(v, V) / V)^(1/G)
Image clamp_gamma(Image image, const ClampGammaParams& params = {});

}  // namespace hdrtone::tmo
