// SPDX-License-Identifier: MIT
#pragma once
// Fixed display curves used by renderers (operators.md section 3). None of them looks at the
// image: the input is scene-linear Rec.709, already exposure-adjusted (--exposure of the
// common pipeline). Outputs are linear display light in [0, 1] that still needs the display
// transfer (sRGB), except AgX minimal, which is display-encoded (about gamma 2.2).
//
// The scalar curves are exposed unclamped for tests; the image operators clamp to [0, 1].

#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "hdrtone/tmo/color_params.hpp"
#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

using Rgb = std::array<float, 3>;

// Narkowicz 2016 fit of the ACES RRT+ODT, per channel, after his 0.6 exposure pre-scale.
float aces_narkowicz(float x);  // the raw fit, no pre-scale, unclamped
Rgb aces_hill(const Rgb& rgb);  // S. Hill's RRT+ODT fit (BakingLab ACES.hlsl), clamped

struct HableParams {
    float white = 11.2f;  // W: linear white point
};
// Hable 2010 (Uncharted 2), blog constants, exposure bias 2 on the input: h(2x) / h(W).
float hable(float x, const HableParams& params = {});

enum class AgxLook { none, golden, punchy };
struct AgxParams {
    AgxLook look = AgxLook::none;
};
// Wrensch 2023 minimal AgX: inset, log2 window, 6th-order sigmoid, look, outset. Encoded.
Rgb agx_minimal(const Rgb& rgb, const AgxParams& params = {});

Rgb pbr_neutral(const Rgb& rgb);  // Khronos PBR Neutral (2024)

struct LottesParams {
    float contrast = 1.6f;   // a
    float shoulder = 0.977f; // d
    float hdr_max = 8.0f;
    float mid_in = 0.18f;
    float mid_out = 0.267f;
};
// Lottes 2016: x^a / (x^(a d) b + c), b and c from f(mid_in) = mid_out, f(hdr_max) = 1.
float lottes(float x, const LottesParams& params = {});

struct ReinhardExtendedParams {
    // L_w; nullopt: the largest luminance of the image; infinity: x / (1 + x).
    std::optional<float> white;
    ColorParams color{};
};
// Reinhard et al. 2002 eq. 4 as a display curve: x (1 + x / L_w^2) / (1 + x).
// white <= 0 or infinite: x / (1 + x). Also the global curve of reinhard02. Inline, with
// 1 / L_w^2 computed once, for per-pixel loops.
class ReinhardExtendedCurve {
public:
    explicit ReinhardExtendedCurve(float white)
        : inv_white2_(std::isinf(white) || !(white > 0.0f) ? 0.0f : 1.0f / (white * white)) {}
    float operator()(float x) const { return x * (1.0f + x * inv_white2_) / (1.0f + x); }
    // The log-log slope d ln f / d ln x = 1 + (x / L_w^2) / (1 + x / L_w^2) - x / (1 + x)
    // (the contrast compression factor, for Mantiuk 2009 colour).
    float slope(float x) const {
        const float t = x * inv_white2_;
        return 1.0f + t / (1.0f + t) - x / (1.0f + x);
    }

private:
    float inv_white2_;
};
inline float reinhard_extended(float x, float white) { return ReinhardExtendedCurve(white)(x); }
inline float reinhard_extended_slope(float x, float white) { return ReinhardExtendedCurve(white).slope(x); }

// The image operators (per channel, or per pixel for Hill, AgX, PBR Neutral; reinhard_extended
// on luminance with the colour re-applied by apply_color).
Image aces(Image image);
Image aces_hill(Image image);
Image hable(Image image, const HableParams& params);
Image agx(Image image, const AgxParams& params);
Image pbr_neutral(Image image);
Image lottes(Image image, const LottesParams& params = {});
Image reinhard_extended(Image image, const ReinhardExtendedParams& params);

}  // namespace hdrtone::tmo
