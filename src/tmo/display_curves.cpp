// SPDX-License-Identifier: MIT
// Display curves of renderers (operators.md section 3), written from the cited sources.

#include "hdrtone/tmo/display_curves.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "core/map.hpp"
#include "hdrtone/color.hpp"
#include "hdrtone/stats.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/luminance_stats.hpp"
#include "tmo/operator_decl.hpp"
#include "tmo/splits.hpp"

namespace hdrtone::tmo {

namespace {

using Mat3 = std::array<std::array<float, 3>, 3>;  // row-major

Rgb mul(const Mat3& m, const Rgb& v) {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

inline float unit(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }
inline Rgb non_negative(const float* p) {
    return {finite_non_negative(p[0]), finite_non_negative(p[1]), finite_non_negative(p[2])};
}

// Runs a pixel curve over the image, clamping the result to [0, 1].
template <typename F>
Image map_rgb(Image image, F f) {
    return map_pixels(std::move(image), [&](const float* in, float* out) {
        const Rgb r = f(non_negative(in));
        for (int c = 0; c < 3; ++c) out[c] = unit(r[c]);
    });
}

// Hill's fit: sRGB -> AP1 with the RRT saturation, and ODT saturation with AP1 -> sRGB.
constexpr Mat3 hill_in{{{0.59719f, 0.35458f, 0.04823f}, {0.07600f, 0.90834f, 0.01566f}, {0.02840f, 0.13383f, 0.83777f}}};
constexpr Mat3 hill_out{{{1.60475f, -0.53108f, -0.07367f}, {-0.10208f, 1.10813f, -0.00605f}, {-0.00327f, -0.07276f, 1.07602f}}};

// AgX minimal (Wrensch 2023): inset and outset matrices, row-major.
constexpr Mat3 agx_inset{{{0.842479f, 0.078434f, 0.079224f}, {0.042328f, 0.878469f, 0.079166f}, {0.042376f, 0.078434f, 0.879143f}}};
constexpr Mat3 agx_outset{{{1.196879f, -0.098021f, -0.099030f}, {-0.052897f, 1.151903f, -0.098961f}, {-0.052972f, -0.098043f, 1.151074f}}};
constexpr float agx_min_ev = -12.47393f;  // log2(0.18) - 10
constexpr float agx_max_ev = 4.026069f;   // log2(0.18) + 6.5

float agx_sigmoid(float x) {
    // 6th-order polynomial fit of the AgX sigmoid:
    // 15.5 x^6 - 40.14 x^5 + 31.96 x^4 - 6.868 x^3 + 0.4298 x^2 + 0.1191 x - 0.00232 (Horner form).
    const double t = x;
    return static_cast<float>(((((((15.5 * t - 40.14) * t + 31.96) * t - 6.868) * t + 0.4298) * t + 0.1191) * t) -
                              0.00232);
}

struct Look {
    Rgb slope;
    float power, saturation;
};
Look look_of(AgxLook look) {
    switch (look) {
        case AgxLook::golden: return {{1.0f, 0.9f, 0.5f}, 0.8f, 0.8f};
        case AgxLook::punchy: return {{1.0f, 1.0f, 1.0f}, 1.35f, 1.4f};
        case AgxLook::none: break;
    }
    return {{1.0f, 1.0f, 1.0f}, 1.0f, 1.0f};
}

// Hable's blog constants (shoulder strength, linear strength, linear angle, toe strength,
// toe numerator, toe denominator).
constexpr float hable_a = 0.15f, hable_b = 0.50f, hable_c = 0.10f, hable_d = 0.20f, hable_e = 0.02f, hable_f = 0.30f;
constexpr float hable_bias = 2.0f;
float hable_partial(float x) {
    return (x * (hable_a * x + hable_c * hable_b) + hable_d * hable_e) /
               (x * (hable_a * x + hable_b) + hable_d * hable_f) -
           hable_e / hable_f;
}

}  // namespace

float aces_narkowicz(float x) { return (x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f); }

Rgb aces_hill(const Rgb& rgb) {
    Rgb v = mul(hill_in, rgb);
    for (float& c : v) {
        // RRT + ODT rational fit
        const float a = c * (c + 0.0245786f) - 0.000090537f;
        const float b = c * (0.983729f * c + 0.4329510f) + 0.238081f;
        c = a / b;
    }
    v = mul(hill_out, v);
    for (float& c : v) c = unit(c);
    return v;
}

float hable(float x, const HableParams& p) { return hable_partial(hable_bias * x) / hable_partial(p.white); }

Rgb agx_minimal(const Rgb& rgb, const AgxParams& p) {
    Rgb v = mul(agx_inset, rgb);
    for (float& c : v) {
        // log2 encoding over 16.5 stops about mid-grey, then the sigmoid
        const float ev = std::clamp(std::log2(std::max(c, 1e-10f)), agx_min_ev, agx_max_ev);
        c = agx_sigmoid((ev - agx_min_ev) / (agx_max_ev - agx_min_ev));
    }
    if (p.look != AgxLook::none) {
        const Look look = look_of(p.look);
        for (int i = 0; i < 3; ++i) v[i] = std::pow(std::max(v[i] * look.slope[i], 0.0f), look.power);
        const float luma = luminance(v[0], v[1], v[2]);
        for (float& c : v) c = luma + look.saturation * (c - luma);
    }
    v = mul(agx_outset, v);
    for (float& c : v) c = unit(c);
    return v;
}

Rgb pbr_neutral(const Rgb& rgb) {
    constexpr float f90 = 0.04f, ks = 0.8f - f90, kd = 0.15f;
    const float x = std::min({rgb[0], rgb[1], rgb[2]});
    const float offset = x < 2.0f * f90 ? x - x * x / (4.0f * f90) : f90;
    Rgb c{rgb[0] - offset, rgb[1] - offset, rgb[2] - offset};
    const float peak = std::max({c[0], c[1], c[2]});
    if (peak <= ks) return c;
    const float d = 1.0f - ks;
    const float new_peak = 1.0f - d * d / (peak + d - ks);
    const float g = 1.0f - 1.0f / (kd * (peak - new_peak) + 1.0f);
    for (float& v : c) v = v * (new_peak / peak) * (1.0f - g) + new_peak * g;
    return c;
}

namespace {

// The curve x^a / (x^(a d) b + c) with b and c solved once from its two anchor points.
class LottesCurve {
public:
    explicit LottesCurve(const LottesParams& p) : a_(p.contrast), ad_(static_cast<double>(p.contrast) * p.shoulder) {
        const double hdr = p.hdr_max, mi = p.mid_in, mo = p.mid_out;
        const double mia = std::pow(mi, a_), miad = std::pow(mi, ad_);
        const double ha = std::pow(hdr, a_), had = std::pow(hdr, ad_);
        const double denom = (had - miad) * mo;
        b_ = (-mia + ha * mo) / denom;
        c_ = (had * mia - ha * miad * mo) / denom;
    }
    float operator()(float x) const {
        const double xd = std::max(0.0f, x);
        return static_cast<float>(std::pow(xd, a_) / (std::pow(xd, ad_) * b_ + c_));
    }

private:
    double a_, ad_, b_ = 0, c_ = 0;
};

}  // namespace

float lottes(float x, const LottesParams& p) { return LottesCurve(p)(x); }

Image aces(Image image) {
    return with_kind(map_values(std::move(image), [](float v) { return unit(aces_narkowicz(0.6f * finite_non_negative(v))); }), ImageKind::display_linear);
}
Image aces_hill(Image image) { return with_kind(map_rgb(std::move(image), [](const Rgb& c) { return aces_hill(c); }), ImageKind::display_linear); }
Image hable(Image image, const HableParams& p) {
    return with_kind(map_values(std::move(image), [&](float v) { return unit(hable(finite_non_negative(v), p)); }), ImageKind::display_linear);
}
Image agx(Image image, const AgxParams& p) { return with_kind(map_rgb(std::move(image), [&](const Rgb& c) { return agx_minimal(c, p); }), ImageKind::display_encoded); }
Image pbr_neutral(Image image) { return with_kind(map_rgb(std::move(image), [](const Rgb& c) { return pbr_neutral(c); }), ImageKind::display_linear); }
Image lottes(Image image, const LottesParams& p) {
    const LottesCurve curve(p);
    return with_kind(map_values(std::move(image), [&](float v) { return unit(curve(finite_non_negative(v))); }), ImageKind::display_linear);
}

namespace {

// {white}: the given white, else the largest luminance of the bands (1 when there are none).
class WhiteGatherer final : public StatsGatherer {
public:
    explicit WhiteGatherer(std::optional<float> white) : white_(white) {}
    void add_rows(const Image& band) override {
        if (white_ || band.empty()) return;
        const float m = max_luminance(band);
        max_ = any_ ? std::max(max_, m) : m;
        any_ = true;
    }
    std::vector<double> finish() override { return {white_ ? *white_ : any_ ? max_ : 1.0f}; }

private:
    std::optional<float> white_;
    float max_ = 0.0f;
    bool any_ = false;
};

}  // namespace

std::unique_ptr<StatsGatherer> reinhard_extended_gatherer(const ReinhardExtendedParams& params) {
    return std::make_unique<WhiteGatherer>(params.white);
}

std::unique_ptr<RowMapper> reinhard_extended_mapper(std::span<const double> stats,
                                                    const ReinhardExtendedParams& params) {
    const ReinhardExtendedCurve curve(static_cast<float>(stats[0]));
    const ColorParams color = params.color;
    return row_mapper([=](Image& band) {
        band = map_luminance_curve(
            std::move(band), color, [=](float l) { return curve(l); }, [=](float l) { return curve.slope(l); });
        map_values_in_place(band, [](float v) { return unit(v); });
        band.set_kind(ImageKind::display_linear);
    });
}

Image reinhard_extended(Image image, const ReinhardExtendedParams& p) {
    return map_with_stats(std::move(image), reinhard_extended_gatherer(p),
                          [&](std::span<const double> s) { return reinhard_extended_mapper(s, p); });
}

}  // namespace hdrtone::tmo
