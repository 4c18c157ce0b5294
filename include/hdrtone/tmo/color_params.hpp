// SPDX-License-Identifier: MIT
#pragma once
// How luminance operators put the colour back (operators.md section 0.5): the operator maps
// each pixel's luminance L_in to L_out, and the colour follows as
//
//   ratio:     C_out = (C_in / L_in)^s * L_out                       (s = 1: plain ratio)
//   mantiuk09: the same with s = saturation * s(c), where c is the local contrast compression
//              (the log-log slope of the tone curve at the pixel) and
//              s(c) = (1 + k1) c^k2 / (1 + k1 c^k2), k1 = 1.48, k2 = 0.82
//              (Mantiuk, Mantiuk, Tomaszewska, Heidrich, "Color Correction for Tone Mapping",
//              Eurographics 2009, eq. 5 with the fitted constants of section 4).

namespace hdrtone {

enum class ColorMode { ratio, mantiuk09 };

struct ColorParams {
    ColorMode mode = ColorMode::ratio;
    float saturation = 1.0f;  // s in [0, 4]; s < 1 desaturates, 0 is grey
};

}  // namespace hdrtone
