// SPDX-License-Identifier: MIT
#include "tmo/color_transfer.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/fast_math.hpp"

#include "hdrtone/color.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone {

namespace {

// Mantiuk et al. 2009, section 4: the fit of s(c) to their colour-matching experiment.
constexpr float m09_k1 = 1.48f;
constexpr float m09_k2 = 0.82f;

}  // namespace

void fill_luminance_plane(const Image& image, std::span<float> lum) {
    const int w = image.width();
    parallel_for_rows(image.height(), w, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const float* p = image.row(y).data();
            float* out = lum.data() + static_cast<std::size_t>(y) * w;
            for (int x = 0; x < w; ++x) out[x] = pixel_luminance(p + 3 * x);
        }
    });
}

std::vector<float> luminance_plane(const Image& image) {
    std::vector<float> lum(image.pixel_count());
    fill_luminance_plane(image, lum);
    return lum;
}

float mantiuk09_saturation(float contrast) {
    if (!(contrast > 0.0f)) return 0.0f;
    const float ck = std::pow(contrast, m09_k2);
    return (1.0f + m09_k1) * ck / (1.0f + m09_k1 * ck);
}

Image apply_color(Image image, std::span<const float> lum_out, const ColorParams& params,
                  std::span<const float> contrast) {
    if (lum_out.size() != image.pixel_count())
        throw std::logic_error("apply_color: the luminance plane does not match the image");
    const bool m09 = params.mode == ColorMode::mantiuk09;
    if (m09 && contrast.size() != image.pixel_count())
        throw std::logic_error("apply_color: mantiuk09 needs the contrast plane");
    const int w = image.width();
    const float s_user = params.saturation;
    if (!m09 && s_user != 1.0f) {
        // One saturation for all: the ratios C / L_in of a row first, their powers in one
        // fast_pow_in_place pass (vectorised, within 0.55 ulp; std::pow is a call per value),
        // then the scale by L_out. Black pixels (L_in = 0) stay black, as in detail::recolor.
        parallel_for_rows(image.height(), w, [&](const RowChunk& c) {
            std::vector<unsigned char> lit(static_cast<std::size_t>(w));
            for (int y = c.y0; y < c.y1; ++y) {
                const std::span<float> row = image.row(y);
                float* px = row.data();
                for (int x = 0; x < w; ++x) {
                    float* p = px + 3 * x;
                    const float l_in = pixel_luminance(p);
                    lit[static_cast<std::size_t>(x)] = l_in > 0.0f;
                    for (int ch = 0; ch < 3; ++ch) p[ch] = l_in > 0.0f ? finite_non_negative(p[ch]) / l_in : 0.0f;
                }
                fast_pow_in_place(row, s_user);
                const float* l_out = lum_out.data() + static_cast<std::size_t>(y) * w;
                for (int x = 0; x < w; ++x) {
                    float* p = px + 3 * x;
                    for (int ch = 0; ch < 3; ++ch) p[ch] = lit[static_cast<std::size_t>(x)] ? p[ch] * l_out[x] : 0.0f;
                }
            }
        });
        return image;
    }
    parallel_for_rows(image.height(), w, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            float* px = image.row(y).data();
            const std::size_t base = static_cast<std::size_t>(y) * w;
            for (int x = 0; x < w; ++x) {
                const float s = m09 ? s_user * mantiuk09_saturation(contrast[base + x]) : s_user;
                detail::recolor(px + 3 * x, pixel_luminance(px + 3 * x), lum_out[base + x], s);
            }
        }
    });
    return image;
}

}  // namespace hdrtone
