// SPDX-License-Identifier: MIT
#pragma once
// The colour adapter of luminance operators, written once (the rule is in
// include/hdrtone/tmo/color_params.hpp): luminance planes, apply_color, and the one-pass
// map_luminance_curve of global operators. Internal to the operators.

#include <cmath>
#include <span>
#include <utility>
#include <vector>

#include "core/huge_pages.hpp"
#include "hdrtone/color.hpp"
#include "hdrtone/image.hpp"
#include "hdrtone/parallel.hpp"
#include "hdrtone/tmo/color_params.hpp"

namespace hdrtone {

// The luminance of one pixel; non-finite and negative channel values count as 0 and a
// non-finite luminance as 0. luminance_plane, apply_color and map_luminance_curve all use this
// one definition.
inline float pixel_luminance(const float* rgb) {
    const float l = luminance(finite_non_negative(rgb[0]), finite_non_negative(rgb[1]), finite_non_negative(rgb[2]));
    return std::isfinite(l) ? l : 0.0f;
}
// The luminance of every pixel, row-major.
std::vector<float> luminance_plane(const Image& image);
// The same into `lum` (image.pixel_count() values), in parallel: a plane allocated without
// zero-filling is then first touched by the threads that fill it.
void fill_luminance_plane(const Image& image, std::span<float> lum);

// s(c) of Mantiuk et al. 2009 (eq. 5), for a contrast compression factor c >= 0.
float mantiuk09_saturation(float contrast);

// Puts the colour back: every pixel of `image` becomes C_out = (C_in / L_in)^s L_out, with L_in
// its own luminance (pixel_luminance) and L_out from `lum_out`, the tone-mapped plane. Works
// in place: pass std::move(image) to avoid a copy. `contrast` (the per-pixel log-log slope of
// the tone curve) is needed for ColorMode::mantiuk09 only. Pixels with L_in = 0 are black;
// negative or non-finite channel values count as 0.
Image apply_color(Image image, std::span<const float> lum_out, const ColorParams& params,
                  std::span<const float> contrast = {});

namespace detail {

// One pixel of apply_color: C = (C / L_in)^s L_out (s == 1: plain ratio), black when L_in = 0.
inline void recolor(float* p, float l_in, float l_out, float s) {
    if (!(l_in > 0.0f)) {  // black stays black (pfstmo writes NaN here)
        p[0] = p[1] = p[2] = 0.0f;
        return;
    }
    if (s == 1.0f) {
        const float k = l_out / l_in;
        for (int ch = 0; ch < 3; ++ch) p[ch] = finite_non_negative(p[ch]) * k;
        return;
    }
    for (int ch = 0; ch < 3; ++ch) p[ch] = std::pow(finite_non_negative(p[ch]) / l_in, s) * l_out;
}

}  // namespace detail

// A global luminance operator in one pass over the image and no plane: every pixel's
// luminance L goes through `curve(L)` (L_out), and with ColorMode::mantiuk09 `slope(L)` gives
// the log-log slope of the curve there; the colour is put back as apply_color does.
template <typename Curve, typename Slope>
Image map_luminance_curve(Image image, const ColorParams& color, Curve curve, Slope slope) {
    const bool m09 = color.mode == ColorMode::mantiuk09;
    const float s_user = color.saturation;
    const int w = image.width();
    parallel_for_rows(image.height(), w, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            float* px = image.row(y).data();
            for (int x = 0; x < w; ++x) {
                float* p = px + 3 * x;
                const float l = pixel_luminance(p);
                const float s = m09 ? s_user * mantiuk09_saturation(slope(l)) : s_user;
                detail::recolor(p, l, curve(l), s);
            }
        }
    });
    image.set_kind(ImageKind::display_linear);  // luminance operators give display-linear light
    return image;
}

// The whole colour adapter of a luminance operator: the luminance plane of `image`, the
// operator's kernel on it, then apply_color, with one plane besides the image (and the
// contrast plane for ColorMode::mantiuk09). `kernel(lum, width, height, contrast)` maps the
// plane `lum` (std::span<float>) from L_in to L_out in place and fills *contrast (the log-log
// slope) when contrast is not null; it is asked for only with ColorMode::mantiuk09.
template <typename Kernel>
Image map_luminance(Image image, const ColorParams& color, Kernel kernel) {
    // Not zero-filled: fill_luminance_plane writes every value (a serial memset of 4 bytes a pixel
    // and its page faults, otherwise); on huge pages when big (fewer page faults).
    std::vector<float, detail::HugePageAllocator<float>> lum(image.pixel_count());
    fill_luminance_plane(image, lum);
    std::vector<float> contrast;
    std::vector<float>* want = color.mode == ColorMode::mantiuk09 ? &contrast : nullptr;
    kernel(std::span<float>(lum), image.width(), image.height(), want);
    return with_kind(apply_color(std::move(image), lum, color, contrast), ImageKind::display_linear);
}

}  // namespace hdrtone
