// SPDX-License-Identifier: MIT
// Registry entries of the renderers' display curves (operators.md section 3). Each takes the
// pipeline's --exposure; none computes anything from the image except reinhard-extended's
// automatic white point.

#include <array>
#include <utility>

#include "hdrtone/tmo/display_curves.hpp"
#include "tmo/spec_helpers.hpp"
#include "tmo/specs.hpp"

namespace hdrtone::specs {

namespace {

constexpr std::array<ParamSpec, 1> hable_params{{
    {.name = "white", .help = "linear white point W: h(2x) / h(W)",
     .default_value = tmo::HableParams{}.white, .min = 0, .min_exclusive = true},
}};

constexpr std::array<std::string_view, 3> agx_looks{"none", "golden", "punchy"};
constexpr std::array<ParamSpec, 1> agx_params{{
    {.name = "look", .type = ParamType::choice,
     .help = "look: none, golden (warm, slope 1/0.9/0.5, power 0.8, saturation 0.8) or punchy "
             "(power 1.35, saturation 1.4)",
     .choices = agx_looks, .default_choice = "none"},
}};

constexpr std::array<ParamSpec, 3> reinhard_extended_params{{
    {.name = "white", .help = "white luminance L_w that maps to 1; inf gives L/(1+L)",
     .auto_default = "the largest luminance of the image", .min = 0, .min_exclusive = true,
     .allow_infinity = true},
    saturation_param,
    color_param,
}};

tmo::AgxLook agx_look(const ParamValues& v) {
    const std::string& look = v.choice("look");
    if (look == "golden") return tmo::AgxLook::golden;
    if (look == "punchy") return tmo::AgxLook::punchy;
    return tmo::AgxLook::none;
}

}  // namespace

const OperatorSpec aces{
    .name = "aces",
    .summary = "ACES filmic curve, Narkowicz's fit (with its 0.6 pre-scale), per channel",
    .description = "f(x) = x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14) of 0.6 x, clamped; mid-grey "
                   "0.18 maps to 0.14 linear.",
    .reference = "K. Narkowicz, ACES Filmic Tone Mapping Curve (blog, 2016); ../shared/docs/operators.md section 3.2",
    .output = OutputKind::display_linear,
    .apply = [](Image img, const ParamValues&) { return tmo::aces(std::move(img)); },
};

const OperatorSpec aces_hill{
    .name = "aces-hill",
    .summary = "ACES RRT+ODT fit by Stephen Hill (sRGB -> AP1 -> fit -> sRGB)",
    .description = "The input matrix (with the RRT saturation), the rational fit per channel and the "
                   "output matrix (ODT saturation), clamped. Desaturates bright colours.",
    .reference = "S. Hill, MJP BakingLab ACES.hlsl; ../shared/docs/operators.md section 3.3",
    .output = OutputKind::display_linear,
    .apply = [](Image img, const ParamValues&) { return tmo::aces_hill(std::move(img)); },
};

const OperatorSpec hable{
    .name = "hable",
    .summary = "Uncharted 2 filmic curve (Hable), blog constants, per channel",
    .description = "h(x) = (x (A x + C B) + D E) / (x (A x + B) + D F) - E / F with A..F = 0.15, 0.5, 0.1, "
                   "0.2, 0.02, 0.3; output h(2 x) / h(W), clamped.",
    .reference = "J. Hable, Filmic Tonemapping Operators (blog, 2010); ../shared/docs/operators.md section 3.4",
    .output = OutputKind::display_linear,
    .params = hable_params,
    .apply = [](Image img, const ParamValues& v) { return tmo::hable(std::move(img), {.white = real(v, "white")}); },
};

const OperatorSpec agx{
    .name = "agx",
    .summary = "AgX, minimal polynomial version (display-encoded output)",
    .description = "Inset matrix, log2 over 16.5 stops about 0.18, 6th-order sigmoid, optional look, "
                   "outset matrix. The result is already display-encoded (about gamma 2.2).",
    .reference = "T. Sobotka's AgX; B. Wrensch's minimal version (2023); ../shared/docs/operators.md section 3.5",
    .output = OutputKind::display_encoded,
    .params = agx_params,
    .apply = [](Image img, const ParamValues& v) { return tmo::agx(std::move(img), {.look = agx_look(v)}); },
};

const OperatorSpec pbr_neutral{
    .name = "pbr-neutral",
    .summary = "Khronos PBR Neutral (2024): exact base colours, compressed highlights",
    .description = "Subtracts a small toe offset, leaves peaks below 0.76 as they are and compresses "
                   "brighter ones, mixing towards grey at the new peak.",
    .reference = "KhronosGroup/ToneMapping PBR_Neutral; ../shared/docs/operators.md section 3.6",
    .output = OutputKind::display_linear,
    .apply = [](Image img, const ParamValues&) { return tmo::pbr_neutral(std::move(img)); },
};

const OperatorSpec lottes{
    .name = "lottes",
    .summary = "Lottes 2016 curve (a = 1.6, d = 0.977, max 8, 0.18 -> 0.267), per channel",
    .description = "f(x) = x^a / (x^(a d) b + c) with b, c such that f(0.18) = 0.267 and f(8) = 1, "
                   "clamped.",
    .reference = "T. Lottes, Advanced Techniques and Optimization of HDR Color Pipelines, GDC 2016; "
                 "../shared/docs/operators.md section 3.7",
    .output = OutputKind::display_linear,
    .apply = [](Image img, const ParamValues&) { return tmo::lottes(std::move(img)); },
};

const OperatorSpec reinhard_extended{
    .name = "reinhard-extended",
    .summary = "extended Reinhard curve x (1 + x / L_w^2) / (1 + x) on luminance",
    .description = "Reinhard et al. 2002 eq. 4 as a fixed display curve on the input luminance (no key "
                   "scaling), colour re-applied by ratio; channels above 1 are clipped.",
    .reference = "Reinhard et al. 2002 eq. 4; ../shared/docs/operators.md section 3.1",
    .output = OutputKind::display_linear,
    .params = reinhard_extended_params,
    .apply = [](Image img, const ParamValues& v) {
        tmo::ReinhardExtendedParams p{.color = color_params(v)};
        if (auto w = optional_real(v, "white")) p.white = *w;
        return tmo::reinhard_extended(std::move(img), p);
    },
};

}  // namespace hdrtone::specs
