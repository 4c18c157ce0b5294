// SPDX-License-Identifier: MIT
#include "hdrtone/color_transfer.hpp"

#include <cmath>
#include <stdexcept>

#include "hdrtone/color.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone {

namespace {

inline float non_negative(float v) { return v > 0.0f && std::isfinite(v) ? v : 0.0f; }

// Mantiuk et al. 2009, section 4: the fit of s(c) to their colour-matching experiment.
constexpr float m09_k1 = 1.48f;
constexpr float m09_k2 = 0.82f;

}  // namespace

std::vector<float> luminance_plane(const Image& image) {
    const int w = image.width();
    std::vector<float> lum(image.pixel_count());
    parallel_for_rows(image.height(), w, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const float* p = image.row(y).data();
            float* out = lum.data() + static_cast<std::size_t>(y) * w;
            for (int x = 0; x < w; ++x) {
                const float l = luminance(non_negative(p[3 * x]), non_negative(p[3 * x + 1]),
                                          non_negative(p[3 * x + 2]));
                out[x] = std::isfinite(l) ? l : 0.0f;
            }
        }
    });
    return lum;
}

float mantiuk09_saturation(float contrast) {
    if (!(contrast > 0.0f)) return 0.0f;
    const float ck = std::pow(contrast, m09_k2);
    return (1.0f + m09_k1) * ck / (1.0f + m09_k1 * ck);
}

Image apply_color(const Image& in, std::span<const float> lum_in, std::span<const float> lum_out,
                  const ColorParams& params, std::span<const float> contrast) {
    if (lum_in.size() != in.pixel_count() || lum_out.size() != in.pixel_count())
        throw std::logic_error("apply_color: luminance planes do not match the image");
    const bool m09 = params.mode == ColorMode::mantiuk09;
    if (m09 && contrast.size() != in.pixel_count())
        throw std::logic_error("apply_color: mantiuk09 needs the contrast plane");
    Image out(in.width(), in.height(), Image::Uninitialized{});
    const int w = in.width();
    const float s_user = params.saturation;
    const bool plain = !m09 && s_user == 1.0f;
    parallel_for_rows(in.height(), w, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const float* src = in.row(y).data();
            float* dst = out.row(y).data();
            const std::size_t base = static_cast<std::size_t>(y) * w;
            for (int x = 0; x < w; ++x) {
                const float li = lum_in[base + x];
                const float lo = lum_out[base + x];
                if (!(li > 0.0f)) {  // black stays black (pfstmo writes NaN here)
                    dst[3 * x] = dst[3 * x + 1] = dst[3 * x + 2] = 0.0f;
                    continue;
                }
                if (plain) {
                    const float k = lo / li;
                    for (int ch = 0; ch < 3; ++ch) dst[3 * x + ch] = non_negative(src[3 * x + ch]) * k;
                    continue;
                }
                const float s = m09 ? s_user * mantiuk09_saturation(contrast[base + x]) : s_user;
                for (int ch = 0; ch < 3; ++ch)
                    dst[3 * x + ch] = std::pow(non_negative(src[3 * x + ch]) / li, s) * lo;
            }
        }
    });
    return out;
}

}  // namespace hdrtone
