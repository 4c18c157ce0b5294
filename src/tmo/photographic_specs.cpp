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

constexpr tmo::Reinhard02Params r02{};
constexpr std::array<ParamSpec, 9> reinhard02_params{{
    {.name = "key", .help = "key a: the log-average luminance maps to a (eq. 2)",
     .default_value = r02.key, .min = 0, .max = 1, .min_exclusive = true},
    {.name = "white", .help = "white point L_white in scaled luminance (eq. 4); inf gives L/(1+L)",
     .auto_default = "the largest scaled luminance (the brightest pixel maps to 1)",
     .min = 0, .min_exclusive = true, .allow_infinity = true},
    {.name = "auto-key", .type = ParamType::flag,
     .help = "estimate the key from the image (Reinhard, JGT 2002), instead of --key"},
    {.name = "local", .type = ParamType::flag,
     .help = "automatic dodging and burning (local adaptation over --scales Gaussian scales)"},
    {.name = "phi", .help = "sharpening phi of the activity normaliser (eq. 7; pfstmo uses 1)",
     .default_value = r02.phi, .min = 0, .max = 100},
    {.name = "epsilon", .help = "activity threshold epsilon of the scale selection (eq. 8)",
     .default_value = r02.epsilon, .min = 0, .max = 1, .min_exclusive = true},
    {.name = "scales", .type = ParamType::integer,
     .help = "number of scales s_i = 1.6^i pixels (the paper uses 8)", .default_value = double(r02.scales),
     .min = 1, .max = 16},
    saturation_param,
    color_param,
}};

constexpr tmo::Drago03Params d03{};
constexpr std::array<ParamSpec, 3> drago03_params{{
    {.name = "bias", .help = "bias b of the adaptive log base (lower: brighter, less contrast)",
     .default_value = d03.bias, .min = 0, .max = 1, .min_exclusive = true},
    saturation_param,
    color_param,
}};

constexpr tmo::Reinhard05Params r05{};
constexpr std::array<ParamSpec, 4> reinhard05_params{{
    {.name = "brightness", .help = "brightness f (intensity f' = exp(-f)); higher is brighter",
     .default_value = r05.brightness, .min = -20, .max = 20},
    {.name = "chromatic", .help = "chromatic adaptation c: 0 adapts to luminance, 1 per channel",
     .default_value = r05.chromatic, .min = 0, .max = 1},
    {.name = "light", .help = "light adaptation l: 1 per pixel, 0 to the image average",
     .default_value = r05.light, .min = 0, .max = 1},
    {.name = "contrast", .help = "contrast m of the photoreceptor response",
     .auto_default = "0.3 + 0.7 k^1.4 from the image key k", .min = 0.3, .max = 1},
}};

}  // namespace

const OperatorSpec reinhard02{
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
    .params = reinhard02_params,
    .apply = [](Image img, const ParamValues& v) {
        return tmo::reinhard02(std::move(img), {.key = real(v, "key"),
                                     .white = optional_real(v, "white"),
                                     .auto_key = v.flag("auto-key"),
                                     .local = v.flag("local"),
                                     .phi = real(v, "phi"),
                                     .epsilon = real(v, "epsilon"),
                                     .scales = static_cast<int>(v.number("scales")),
                                     .color = color_params(v)});
    },
    .work_bytes_per_pixel = 32,  // --local: the luminance, adaptation and three blur planes
};

const OperatorSpec drago03{
    .name = "drago03",
    .summary = "adaptive logarithmic mapping",
    .description =
        "L_d = log(1 + L_w) / (log10(1 + L_wmax) log(2 + 8 (L_w / L_wmax)^(log b / log 0.5))), L_w the "
        "luminance over its log-average (delta 1e-4): the log base moves from 2 in the shadows to 10 "
        "at the brightest pixel, which maps to 1. True Rec.709 luminance; colour by ratio.",
    .reference = "F. Drago, K. Myszkowski, T. Annen, N. Chiba, Adaptive Logarithmic Mapping for "
                 "Displaying High Contrast Scenes, Computer Graphics Forum 22(3) 2003",
    .output = OutputKind::display_linear,
    .params = drago03_params,
    .apply = [](Image img, const ParamValues& v) {
        return tmo::drago03(std::move(img), {.bias = real(v, "bias"), .color = color_params(v)});
    },
};

const OperatorSpec reinhard05{
    .name = "reinhard05",
    .summary = "photoreceptor model (Reinhard & Devlin), per channel",
    .description =
        "C' = C / (C + (f' I_a)^m) per channel, I_a blending the pixel's channel (c), its luminance and "
        "the image averages (l); m from the image key; the responses are normalised to [0, 1] and used "
        "as display values.",
    .reference = "E. Reinhard, K. Devlin, Dynamic Range Reduction Inspired by Photoreceptor "
                 "Physiology, IEEE TVCG 11(1) 2005",
    .output = OutputKind::display_encoded,
    .params = reinhard05_params,
    .apply = [](Image img, const ParamValues& v) {
        return tmo::reinhard05(std::move(img), {.brightness = real(v, "brightness"),
                                     .chromatic = real(v, "chromatic"),
                                     .light = real(v, "light"),
                                     .contrast = optional_real(v, "contrast")});
    },
};

}  // namespace hdrtone::specs
