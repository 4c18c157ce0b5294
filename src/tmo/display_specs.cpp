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

using tmo::AgxParams, tmo::HableParams, tmo::ReinhardExtendedParams;

constexpr std::array hable_params{
    param<&HableParams::white>({.name = "white", .help = "linear white point W: h(2x) / h(W)",
                                .min = 0, .min_exclusive = true}),
};

constexpr std::array<std::string_view, 3> agx_looks{"none", "golden", "punchy"};  // AgxLook's order
constexpr std::array agx_params{
    param<&AgxParams::look>({.name = "look",
                             .help = "look: none, golden (warm, slope 1/0.9/0.5, power 0.8, saturation 0.8) or "
                                     "punchy (power 1.35, saturation 1.4)",
                             .choices = agx_looks}),
};

constexpr std::array reinhard_extended_params{
    param<&ReinhardExtendedParams::white>({.name = "white",
                                           .help = "white luminance L_w that maps to 1; inf gives L/(1+L)",
                                           .auto_default = "the largest luminance of the image",
                                           .min = 0, .min_exclusive = true, .allow_infinity = true}),
    saturation_param<&ReinhardExtendedParams::color>(),
    color_param<&ReinhardExtendedParams::color>(),
};

}  // namespace

const OperatorSpec aces = typed_operator<NoParams>({
    .name = "aces",
    .summary = "ACES filmic curve, Narkowicz's fit (with its 0.6 pre-scale), per channel",
    .description = "f(x) = x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14) of 0.6 x, clamped; mid-grey "
                   "0.18 maps to 0.14 linear.",
    .reference = "K. Narkowicz, ACES Filmic Tone Mapping Curve (blog, 2016); operators.md section 3.2",
    .output = OutputKind::display_linear,
    .scope = Scope::pointwise,
}, [](Image img, const NoParams&) { return tmo::aces(std::move(img)); });

const OperatorSpec aces_hill = typed_operator<NoParams>({
    .name = "aces-hill",
    .summary = "ACES RRT+ODT fit by Stephen Hill (sRGB -> AP1 -> fit -> sRGB)",
    .description = "The input matrix (with the RRT saturation), the rational fit per channel and the "
                   "output matrix (ODT saturation), clamped. Desaturates bright colours.",
    .reference = "S. Hill, MJP BakingLab ACES.hlsl; operators.md section 3.3",
    .output = OutputKind::display_linear,
    .scope = Scope::pointwise,
}, [](Image img, const NoParams&) { return tmo::aces_hill(std::move(img)); });

const OperatorSpec hable = typed_operator<HableParams>({
    .name = "hable",
    .summary = "Uncharted 2 filmic curve (Hable), blog constants, per channel",
    .description = "h(x) = (x (A x + C B) + D E) / (x (A x + B) + D F) - E / F with A..F = 0.15, 0.5, 0.1, "
                   "0.2, 0.02, 0.3; output h(2 x) / h(W), clamped.",
    .reference = "J. Hable, Filmic Tonemapping Operators (blog, 2010); operators.md section 3.4",
    .output = OutputKind::display_linear,
    .scope = Scope::pointwise,
    .params = hable_params,
}, [](Image img, const HableParams& p) { return tmo::hable(std::move(img), p); });

const OperatorSpec agx = typed_operator<AgxParams>({
    .name = "agx",
    .summary = "AgX, minimal polynomial version (display-encoded output)",
    .description = "Inset matrix, log2 over 16.5 stops about 0.18, 6th-order sigmoid, optional look, "
                   "outset matrix. The result is already display-encoded (about gamma 2.2).",
    .reference = "T. Sobotka's AgX; B. Wrensch's minimal version (2023); operators.md section 3.5",
    .output = OutputKind::display_encoded,
    .scope = Scope::pointwise,
    .params = agx_params,
}, [](Image img, const AgxParams& p) { return tmo::agx(std::move(img), p); });

const OperatorSpec pbr_neutral = typed_operator<NoParams>({
    .name = "pbr-neutral",
    .summary = "Khronos PBR Neutral (2024): exact base colours, compressed highlights",
    .description = "Subtracts a small toe offset, leaves peaks below 0.76 as they are and compresses "
                   "brighter ones, mixing towards grey at the new peak.",
    .reference = "KhronosGroup/ToneMapping PBR_Neutral; operators.md section 3.6",
    .output = OutputKind::display_linear,
    .scope = Scope::pointwise,
}, [](Image img, const NoParams&) { return tmo::pbr_neutral(std::move(img)); });

const OperatorSpec lottes = typed_operator<NoParams>({
    .name = "lottes",
    .summary = "Lottes 2016 curve (a = 1.6, d = 0.977, max 8, 0.18 -> 0.267), per channel",
    .description = "f(x) = x^a / (x^(a d) b + c) with b, c such that f(0.18) = 0.267 and f(8) = 1, "
                   "clamped.",
    .reference = "T. Lottes, Advanced Techniques and Optimization of HDR Color Pipelines, GDC 2016; "
                 "operators.md section 3.7",
    .output = OutputKind::display_linear,
    .scope = Scope::pointwise,
}, [](Image img, const NoParams&) { return tmo::lottes(std::move(img)); });

constexpr std::array<StatSpec, 1> white_stats{{
    {.name = "white", .help = "the white luminance (the largest luminance unless --white)", .luminance = true}}};

const OperatorSpec reinhard_extended = typed_split<ReinhardExtendedParams>(typed_operator<ReinhardExtendedParams>({
    .name = "reinhard-extended",
    .summary = "extended Reinhard curve x (1 + x / L_w^2) / (1 + x) on luminance",
    .description = "Reinhard et al. 2002 eq. 4 as a fixed display curve on the input luminance (no key "
                   "scaling), colour re-applied by ratio; channels above 1 are clipped.",
    .reference = "Reinhard et al. 2002 eq. 4; operators.md section 3.1",
    .output = OutputKind::display_linear,
    .scope = Scope::global,
    .params = reinhard_extended_params,
    .stats = white_stats,
}, [](Image img, const ReinhardExtendedParams& p) { return tmo::reinhard_extended(std::move(img), p); }),
    [](const ReinhardExtendedParams& p, int, int) { return tmo::reinhard_extended_gatherer(p); },
    [](std::span<const double> s, const ReinhardExtendedParams& p) { return tmo::reinhard_extended_mapper(s, p); });

}  // namespace hdrtone::specs
