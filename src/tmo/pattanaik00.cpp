// SPDX-License-Identifier: MIT
// Pattanaik et al. 2000, the static visual adaptation model, and the local adaptation of
// Pattanaik & Yee 2002 (operators.md section 2.9).

#include "hdrtone/tmo/pattanaik00.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "core/fast_math.hpp"
#include "core/map.hpp"
#include "hdrtone/parallel.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/luminance_stats.hpp"
#include "tmo/operator_decl.hpp"
#include "tmo/splits.hpp"

namespace hdrtone::tmo {

namespace {

constexpr double white_factor = 5.0;        // white = 5 x the adaptation luminance
constexpr double dark_factor = 32.0 / 5.0;  // dark = the adaptation luminance / 6.4
constexpr double display_adaptation = 25.0;  // cd/m^2, the display's mid level
constexpr double log_delta = 1e-4;           // of the log-average (pfstmo)
constexpr int local_radius = 4;              // the local mean's disc, 49 pixels

inline float pow_f(float a, float b) { return fast_exp2(b * fast_log2(a)); }

double response(double l, double sigma) {
    const double ln = std::pow(l, pattanaik00_n);
    return ln / (ln + std::pow(sigma, pattanaik00_n));
}

// The linear map of eq. 13 of the scene's response range into the display's, and the
// inverse display model: written once, shared by the global and local paths.
class DisplayMap {
public:
    explicit DisplayMap(const Pattanaik00State& s) {
        const double d_white = display_adaptation * white_factor, d_dark = display_adaptation / dark_factor;
        sigma_d_ = pattanaik00_sigma_cone(display_adaptation);
        const double ref_white_d = response(d_white, sigma_d_), ref_dark_d = response(d_dark, sigma_d_);
        // The slope of the display's response per decade, which normalises the colour exponent.
        slope_d_ = (ref_white_d - ref_dark_d) / (std::log10(d_white) - std::log10(d_dark));
        const double sc = pattanaik00_sigma_cone(s.cone), sr = pattanaik00_sigma_rod(s.rod);
        const double ref_white_s = s.cone_bleach * response(s.cone * white_factor, sc) +
                                   s.rod_bleach * response(s.rod * white_factor, sr);
        const double ref_dark_s = s.cone_bleach * response(s.cone / dark_factor, sc) +
                                  s.rod_bleach * response(s.rod / dark_factor, sr);
        // Scale at most 1; the scene's white lands on the display's white when it is above
        // it, else the scene's dark on the display's dark.
        const double scale = (ref_white_d - ref_dark_d) / (ref_white_s - ref_dark_s);
        if (scale != 1.0) {
            const double y = std::min(scale, 1.0);
            if (ref_white_s > ref_white_d) {
                x_ = ref_white_s, y_ = y, z_ = ref_white_d;
            } else if (ref_dark_s < ref_dark_d) {
                x_ = ref_dark_s, y_ = y, z_ = ref_dark_d;
            }
        }
        gain_ = static_cast<float>(sigma_d_ / d_white);
    }

    // The display luminance (fraction of the display's white) for a scene response.
    float luminance(float r_lum) const {
        float ra = static_cast<float>((r_lum - x_) * y_ + z_);
        ra = ra < 1.0f ? std::max(ra, 0.0f) : 0.9999999f;
        return ra > 0.0f ? gain_ * pow_f(ra / (1.0f - ra), static_cast<float>(1.0 / pattanaik00_n)) : 0.0f;
    }
    double display_slope() const { return slope_d_; }

private:
    double sigma_d_ = 0, slope_d_ = 1, x_ = 0, y_ = 1, z_ = 0;
    float gain_ = 0;
};

// What the model needs per adaptation level: B, sigma^n.
struct Receptors {
    float cone_bleach, rod_bleach, cone_sigma_n, rod_sigma_n;
};

Receptors receptors(const Pattanaik00State& s) {
    return {static_cast<float>(s.cone_bleach), static_cast<float>(s.rod_bleach),
            static_cast<float>(std::pow(pattanaik00_sigma_cone(s.cone), pattanaik00_n)),
            static_cast<float>(std::pow(pattanaik00_sigma_rod(s.rod), pattanaik00_n))};
}

// One pixel (rgb in place): cone and rod responses, the display luminance I, and the colour
// C = I ((C / L)^S R_cone + R_rod) with S the cone response's slope over the display's.
inline void map_pixel(float* p, float l, const Receptors& r, const DisplayMap& d, float inv_slope_d) {
    if (!(l > 0.0f)) {
        p[0] = p[1] = p[2] = 0.0f;
        return;
    }
    const float log2_l = fast_log2(l);
    const float ln = fast_exp2(static_cast<float>(pattanaik00_n) * log2_l);
    const float cone_den = ln + r.cone_sigma_n;
    float r_rod = r.rod_bleach * ln / (ln + r.rod_sigma_n);
    float r_cone = r.cone_bleach * ln / cone_den;
    const float r_lum = r_rod + r_cone;
    if (r_lum > 0.0f) {
        r_rod /= r_lum;
        r_cone /= r_lum;
    }
    const float s_color = r.cone_bleach * static_cast<float>(pattanaik00_n) * r.cone_sigma_n * ln /
                          (cone_den * cone_den) * inv_slope_d;
    const float i = d.luminance(r_lum);
    for (int c = 0; c < 3; ++c) {
        const float v = finite_non_negative(p[c]);
        const float chroma = v > 0.0f ? fast_exp2(s_color * (fast_log2(v) - log2_l)) : 0.0f;
        p[c] = std::clamp(i * (chroma * r_cone + r_rod), 0.0f, 1.0f);
    }
}

}  // namespace

double pattanaik00_sigma_cone(double a) {
    const double k = 1.0 / (5.0 * a + 1.0), k4 = k * k * k * k;
    return 12.9223 * a / (k4 * a + 0.171 * (1 - k4) * (1 - k4) * std::cbrt(a));
}

double pattanaik00_sigma_rod(double a) {
    const double j = 1.0 / (5e4 * a + 1.0), j2 = j * j;
    const double q = 1 - j2;
    return 2.5874 * a / (19000.0 * j2 * a + 0.2615 * q * q * q * q * std::pow(a, 1.0 / 6.0));
}

Pattanaik00State pattanaik00_steady_state(double cone, double rod) {
    return {.cone = cone, .rod = rod, .cone_bleach = 2e6 / (2e6 + cone), .rod_bleach = 0.04 / (0.04 + rod)};
}

namespace {

// The state from the image's log-average (cd/m^2), unless both levels are given.
Pattanaik00State state_from_log_average(double log_average, const Pattanaik00Params& p) {
    const double from_image = white_factor * std::max(log_average - log_delta, 1e-6);
    return pattanaik00_steady_state(p.cone ? *p.cone : from_image, p.rod ? *p.rod : from_image);
}

}  // namespace

Pattanaik00State pattanaik00_state(const Image& image, const Pattanaik00Params& p) {
    if (p.cone && p.rod) return pattanaik00_steady_state(*p.cone, *p.rod);
    return state_from_log_average(luminance_stats(image, log_delta).log_average, p);
}

Pattanaik00State pattanaik00_step(const Pattanaik00State& s, double goal_cone, double goal_rod, double dt) {
    constexpr double t0_cone = 0.080, t0_rod = 0.150;  // s
    constexpr double tau_cone = 110.0, tau_rod = 400.0;  // s, pigment regeneration
    constexpr double kappa_cone = 2.2e8, kappa_rod = 16.0;  // cd/m^2 s, bleaching
    Pattanaik00State n = s;
    n.cone += (1.0 - std::exp(-dt / t0_cone)) * (goal_cone - s.cone);
    n.rod += (1.0 - std::exp(-dt / t0_rod)) * (goal_rod - s.rod);
    n.cone_bleach += dt * (1.0 - s.cone_bleach) / tau_cone - dt * goal_cone * s.cone_bleach / kappa_cone;
    n.rod_bleach += dt * (1.0 - s.rod_bleach) / tau_rod - dt * goal_rod * s.rod_bleach / kappa_rod;
    return n;
}

namespace {

// The global model on an image in input units: each pixel is multiplied by `scale` (to cd/m^2)
// and mapped in the same pass.
void map_global(Image& image, float scale, const Pattanaik00State& state) {
    const DisplayMap display(state);
    const float inv_slope_d = static_cast<float>(1.0 / display.display_slope());
    const Receptors r = receptors(state);
    image = map_pixels(std::move(image), [&](const float*, float* p) {
        if (scale != 1.0f) p[0] *= scale, p[1] *= scale, p[2] *= scale;
        map_pixel(p, pixel_luminance(p), r, display, inv_slope_d);
    });
    image.set_kind(ImageKind::display_linear);
}

// The local model on an image in cd/m^2.
Image apply_local(Image image, const Pattanaik00State& state);

void to_luminance_units(Image& image, float scale) {
    if (scale != 1.0f) map_values_in_place(image, [scale](float v) { return v * scale; });
}

}  // namespace

std::unique_ptr<StatsGatherer> pattanaik00_gatherer(const Pattanaik00Params& params) {
    if (params.local) return nullptr;
    return luminance_gatherer(log_delta, params.luminance_scale);
}

std::unique_ptr<RowMapper> pattanaik00_mapper(std::span<const double> stats, const Pattanaik00Params& params) {
    const Pattanaik00State state = state_from_log_average(luminance_stats_from(stats).log_average, params);
    return row_mapper([state, scale = params.luminance_scale](Image& band) { map_global(band, scale, state); });
}

Image pattanaik00(Image image, const Pattanaik00Params& params) {
    if (!params.local) {
        return map_with_stats(std::move(image), pattanaik00_gatherer(params),
                              [&](std::span<const double> s) { return pattanaik00_mapper(s, params); });
    }
    to_luminance_units(image, params.luminance_scale);
    const Pattanaik00State state = pattanaik00_state(image, params);
    return apply_local(std::move(image), state);
}

Image pattanaik00(Image image, const Pattanaik00Params& params, const Pattanaik00State& state) {
    if (!params.local) {
        map_global(image, params.luminance_scale, state);
        return image;
    }
    to_luminance_units(image, params.luminance_scale);
    return apply_local(std::move(image), state);
}

Image pattanaik00_frame(Image image, const Pattanaik00Params& params,
                        std::optional<Pattanaik00State>& state, double dt) {
    to_luminance_units(image, params.luminance_scale);
    const Pattanaik00State goal = pattanaik00_state(image, params);
    state = state ? pattanaik00_step(*state, goal.cone, goal.rod, dt) : goal;
    if (!params.local) {
        map_global(image, 1.0f, *state);  // already in cd/m^2
        return image;
    }
    return apply_local(std::move(image), *state);
}

namespace {

Image apply_local(Image image, const Pattanaik00State& state) {
    const DisplayMap display(state);
    const float inv_slope_d = static_cast<float>(1.0 / display.display_slope());
    const int w = image.width(), h = image.height();
    // Local: each pixel adapts to the mean luminance of the disc of radius 4 around it, each
    // neighbour weighted by exp(-(log5 L(q) - log5 L(p))^6), so that pixels across an edge
    // (a factor of 5 and more) barely count and no halo forms. Every pixel of the disc inside
    // the image counts (pfstmo skips row and column 0).
    const std::vector<float> lum = luminance_plane(image);
    std::vector<float> log5(lum.size());
    const float inv_log2_5 = static_cast<float>(1.0 / std::log2(5.0));
    for_each_pixel(w, h, [&](std::size_t k) { log5[k] = fast_log2(std::max(lum[k], 1e-12f)) * inv_log2_5; });
    constexpr float log2_e = 1.4426950408889634f;
    // half widths of the disc's rows: |kx| <= sqrt(16 - ky^2)
    std::array<int, 2 * local_radius + 1> disc_half_width{};
    for (int ky = -local_radius; ky <= local_radius; ++ky)
        disc_half_width[ky + local_radius] = static_cast<int>(std::sqrt(static_cast<double>(local_radius * local_radius - ky * ky)));
    parallel_for_rows(h, w, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            float* px = image.row(y).data();
            for (int x = 0; x < w; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * w + x;
                const float l = lum[i];
                if (!(l > 0.0f)) {
                    px[3 * x] = px[3 * x + 1] = px[3 * x + 2] = 0.0f;
                    continue;
                }
                const float centre = log5[i];
                float sum = 0, num = 0;
                for (int ky = std::max(-local_radius, -y); ky <= std::min(local_radius, h - 1 - y); ++ky) {
                    const int half = disc_half_width[ky + local_radius];
                    const std::size_t row = static_cast<std::size_t>(y + ky) * w;
                    const int k0 = std::max(-half, -x), k1 = std::min(half, w - 1 - x);
                    const float* lq = lum.data() + row + x;
                    const float* gq = log5.data() + row + x;
                    for (int kx = k0; kx <= k1; ++kx) {
                        // exp(-d^6) as 2^(-d^6 log2 e): branch-free, so the row of taps vectorises
                        const float d = gq[kx] - centre, d2 = d * d;
                        const float wq = fast_exp2(-(d2 * d2 * d2) * log2_e);
                        sum += wq * lq[kx];
                        num += wq;
                    }
                }
                const double adapt = sum / num;  // num >= 1: the pixel itself has weight 1
                const Receptors r = receptors(pattanaik00_steady_state(adapt, adapt));
                map_pixel(px + 3 * x, l, r, display, inv_slope_d);
            }
        }
    });
    return with_kind(std::move(image), ImageKind::display_linear);
}

}  // namespace

}  // namespace hdrtone::tmo
