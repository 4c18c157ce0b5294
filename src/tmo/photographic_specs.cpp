// SPDX-License-Identifier: MIT
// Registry entries of the scene-adaptive photographic operators: Reinhard 2002, Drago 2003,
// Reinhard & Devlin 2005. Defaults come from the parameter structs.

#include <array>
#include <utility>

#include "hdrtone/tmo/drago03.hpp"
#include "hdrtone/tmo/reinhard02.hpp"
#include "hdrtone/tmo/reinhard05.hpp"
#include "tmo/spec_helpers.hpp"
#include "tmo/specs.hpp"

namespace hdrtone::specs {

namespace {

using tmo::Drago03Params, tmo::Reinhard02Params, tmo::Reinhard05Params;

constexpr std::array reinhard02_params{
    param<&Reinhard02Params::key>({.name = "key", .help = "key a: the log-average luminance maps to a (eq. 2)",
                                   .min = 0, .max = 1, .min_exclusive = true}),
    param<&Reinhard02Params::white>({.name = "white",
                                     .help = "white point L_white in scaled luminance (eq. 4); inf gives L/(1+L)",
                                     .auto_default = "the largest scaled luminance (the brightest pixel maps to 1)",
                                     .min = 0, .min_exclusive = true, .allow_infinity = true}),
    param<&Reinhard02Params::auto_key>({.name = "auto-key",
                                        .help = "estimate the key from the image (Reinhard, JGT 2002), instead of --key"}),
    param<&Reinhard02Params::local>({.name = "local",
                                     .help = "automatic dodging and burning (local adaptation over --scales Gaussian scales)"}),
    param<&Reinhard02Params::phi>({.name = "phi", .help = "sharpening phi of the activity normaliser (eq. 7; pfstmo uses 1)",
                                   .min = 0, .max = 100, .local_only = true}),
    param<&Reinhard02Params::epsilon>({.name = "epsilon", .help = "activity threshold epsilon of the scale selection (eq. 8)",
                                       .min = 0, .max = 1, .min_exclusive = true, .local_only = true}),
    param<&Reinhard02Params::scales>({.name = "scales", .help = "number of scales s_i = 1.6^i pixels (the paper uses 8)",
                                      .min = 1, .max = 16, .local_only = true}),
    saturation_param<&Reinhard02Params::color>(),
    color_param<&Reinhard02Params::color>(),
};

constexpr std::array drago03_params{
    param<&Drago03Params::bias>({.name = "bias", .help = "bias b of the adaptive log base (lower: brighter, less contrast)",
                                 .min = 0, .max = 1, .min_exclusive = true}),
    saturation_param<&Drago03Params::color>(),
    color_param<&Drago03Params::color>(),
};

constexpr std::array reinhard05_params{
    param<&Reinhard05Params::brightness>({.name = "brightness",
                                          .help = "brightness f (intensity f' = exp(-f)); higher is brighter",
                                          .min = -20, .max = 20}),
    param<&Reinhard05Params::chromatic>({.name = "chromatic",
                                         .help = "chromatic adaptation c: 0 adapts to luminance, 1 per channel",
                                         .min = 0, .max = 1}),
    param<&Reinhard05Params::light>({.name = "light", .help = "light adaptation l: 1 per pixel, 0 to the image average",
                                     .min = 0, .max = 1}),
    param<&Reinhard05Params::contrast>({.name = "contrast", .help = "contrast m of the photoreceptor response",
                                        .auto_default = "0.3 + 0.7 k^1.4 from the image key k", .min = 0.3, .max = 1}),
};

constexpr std::array reinhard02_tunables{TunableParam{"key", 0.02, 0.8, true},
                                         TunableParam{"white", 0.5, 64, true}};
constexpr std::array drago03_tunables{TunableParam{"bias", 0.5, 1.0, false}};
constexpr std::array reinhard05_tunables{TunableParam{"brightness", -8, 8, false},
                                         TunableParam{"contrast", 0.3, 1.0, false}};

constexpr std::array<StatSpec, 9> reinhard05_stats{{
    luminance_stat_specs[0], luminance_stat_specs[1], luminance_stat_specs[2], luminance_stat_specs[3],
    {.name = "mean_r", .help = "the mean red value", .luminance = true},
    {.name = "mean_g", .help = "the mean green value", .luminance = true},
    {.name = "mean_b", .help = "the mean blue value", .luminance = true},
    {.name = "response_min", .help = "the smallest photoreceptor response (second pass)"},
    {.name = "response_max", .help = "the largest photoreceptor response (second pass)"},
}};

}  // namespace

const OperatorSpec reinhard02 = typed_split<Reinhard02Params>(typed_operator<Reinhard02Params>({
    .name = "reinhard02",
    .summary = "photographic tone reproduction, global or with dodging and burning",
    .description =
        "L_s = a L / L_av (L_av the log-average, delta 1e-5); global: L_d = L_s (1 + L_s / L_white^2) / "
        "(1 + L_s). --local: L_d = L_s / (1 + V), V the Gaussian average of L_s at the first of 8 scales "
        "(1 to 1.6^7 pixels) whose centre-surround activity exceeds epsilon. Colour by ratio.",
    .reference = "E. Reinhard, M. Stark, P. Shirley, J. Ferwerda, Photographic Tone Reproduction for "
                 "Digital Images, ACM TOG 21(3) 2002; E. Reinhard, Parameter Estimation for "
                 "Photographic Tone Reproduction, JGT 7(1) 2002",
    .output = OutputKind::display_linear,
    .scope = Scope::global,
    .local_switch = "local",
    .params = reinhard02_params,
    .tunables = reinhard02_tunables,
    .work_bytes_per_pixel = 32,  // --local: the luminance, adaptation and three blur planes
    .stats = luminance_stat_specs,
}, [](Image img, const Reinhard02Params& p) { return tmo::reinhard02(std::move(img), p); }),
    [](const Reinhard02Params& p, int, int) { return tmo::reinhard02_gatherer(p); },
    [](std::span<const double> s, const Reinhard02Params& p) { return tmo::reinhard02_mapper(s, p); });

const OperatorSpec drago03 = typed_split<Drago03Params>(typed_operator<Drago03Params>({
    .name = "drago03",
    .summary = "adaptive logarithmic mapping",
    .description =
        "L_d = log(1 + L_w) / (log10(1 + L_wmax) log(2 + 8 (L_w / L_wmax)^(log b / log 0.5))), L_w the "
        "luminance over its log-average (delta 1e-4): the log base moves from 2 in the shadows to 10 "
        "at the brightest pixel, which maps to 1. True Rec.709 luminance; colour by ratio.",
    .reference = "F. Drago, K. Myszkowski, T. Annen, N. Chiba, Adaptive Logarithmic Mapping for "
                 "Displaying High Contrast Scenes, Computer Graphics Forum 22(3) 2003",
    .output = OutputKind::display_linear,
    .scope = Scope::global,
    .params = drago03_params,
    .tunables = drago03_tunables,
    .stats = luminance_stat_specs,
}, [](Image img, const Drago03Params& p) { return tmo::drago03(std::move(img), p); }),
    [](const Drago03Params&, int, int) { return tmo::drago03_gatherer(); },
    [](std::span<const double> s, const Drago03Params& p) { return tmo::drago03_mapper(s, p); });

const OperatorSpec reinhard05 = typed_split<Reinhard05Params>(typed_operator<Reinhard05Params>({
    .name = "reinhard05",
    .summary = "photoreceptor model (Reinhard & Devlin), per channel",
    .description =
        "C' = C / (C + (f' I_a)^m) per channel, I_a blending the pixel's channel (c), its luminance and "
        "the image averages (l); m from the image key; the responses are normalised to [0, 1] and used "
        "as display values.",
    .reference = "E. Reinhard, K. Devlin, Dynamic Range Reduction Inspired by Photoreceptor "
                 "Physiology, IEEE TVCG 11(1) 2005",
    .output = OutputKind::display_encoded,
    .scope = Scope::global,
    .params = reinhard05_params,
    .tunables = reinhard05_tunables,
    .stats = reinhard05_stats,
}, [](Image img, const Reinhard05Params& p) { return tmo::reinhard05(std::move(img), p); }),
    [](const Reinhard05Params& p, int, int) { return tmo::reinhard05_gatherer(p); },
    [](std::span<const double> s, const Reinhard05Params& p) { return tmo::reinhard05_mapper(s, p); });

}  // namespace hdrtone::specs
