// SPDX-License-Identifier: MIT
#pragma once
// Reinhard & Devlin, "Dynamic Range Reduction Inspired by Photoreceptor Physiology", IEEE
// TVCG 11(1), 2005. operators.md section 2.4. Per colour channel; the normalised response
// in [0, 1] is used as display values (display-encoded, as pfstmo and OpenCV treat it).

#include <optional>

#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

struct Reinhard05Params {
    float brightness = 0.0f;  // f: intensity f' = exp(-f)
    float chromatic = 0.0f;   // c in [0, 1]: 0 adapts to luminance, 1 to each channel
    float light = 1.0f;       // l in [0, 1]: 1 adapts per pixel, 0 to the image average
    std::optional<float> contrast;  // m in [0.3, 1]; nullopt: 0.3 + 0.7 k^1.4 from the image key k
};

Image reinhard05(Image image, const Reinhard05Params& params = {});

}  // namespace hdrtone::tmo
