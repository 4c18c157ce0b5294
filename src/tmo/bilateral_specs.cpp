// SPDX-License-Identifier: MIT
// Registry entries of the local contrast operators built on edge-aware filtering and contrast
// pyramids: Durand & Dorsey 2002 and Mantiuk, Myszkowski & Seidel 2006. Defaults come from the
// parameter structs.

#include <array>
#include <utility>

#include "hdrtone/tmo/durand02.hpp"
#include "hdrtone/tmo/mantiuk06.hpp"
#include "tmo/spec_helpers.hpp"
#include "tmo/specs.hpp"

namespace hdrtone::specs {

namespace {

constexpr tmo::Durand02Params d02{};
constexpr std::array<ParamSpec, 5> durand02_params{{
    {.name = "contrast",
     .help = "output contrast of the base layer as a plain ratio (the paper's 5:1); pfstmo's and "
             "Luminance HDR's base contrast 5 is in natural-log units, i.e. a ratio of e^5 = 148",
     .default_value = d02.contrast, .min = 1, .max = 1e6, .min_exclusive = true},
    {.name = "sigma-spatial", .help = "spatial sigma of the bilateral filter", .unit = "pixels",
     .auto_default = "2 % of the larger image side (the paper's choice)", .min = 0.5, .max = 1000},
    {.name = "sigma-range",
     .help = "range sigma of the bilateral filter, kernel exp(-d^2 / (2 sigma^2)) on log10 luminance "
             "(pfstmo's -r in ln units without the 2: divide it by 3.26)",
     .unit = "decades", .default_value = d02.sigma_range, .min = 0.01, .max = 10},
    saturation_param,
    color_param,
}};

constexpr tmo::Mantiuk06Params m06{};
constexpr ParamSpec m06_saturation{
    .name = "saturation",
    .help = "colour saturation s: C_out = (C / L)^s L_out (the paper's 0.8; 1 keeps the input's ratios)",
    .default_value = m06.color.saturation, .min = 0, .max = 4, .min_exclusive = true};
constexpr std::array<ParamSpec, 7> mantiuk06_params{{
    {.name = "factor",
     .help = "contrast mapping: the responses (JNDs) are multiplied by it; with --contrast-equalization "
             "the equalised responses are scaled by it (lower: stronger compression)",
     .default_value = m06.factor, .min = 0, .max = 1, .min_exclusive = true},
    {.name = "contrast-equalization", .type = ParamType::flag,
     .help = "histogram-equalise the contrast responses of all pyramid levels instead of scaling them"},
    {.name = "detail",
     .help = "contrasts are multiplied by it before the transducer and divided after its inverse "
             "(above 1: strong edges compressed more); 1 is the paper",
     .default_value = m06.detail, .min = 0.1, .max = 10},
    {.name = "tolerance", .help = "stop the conjugate-gradient solve at ||b - A x|| <= tolerance ||b||",
     .default_value = m06.tolerance, .min = 1e-7, .max = 0.1},
    m06_saturation,
    color_param,
    {.name = "max-iterations", .type = ParamType::integer,
     .help = "safety cap on the solver's iterations (a warning-free run converges well before it)",
     .default_value = double(m06.max_iterations), .min = 1, .max = 100000},
}};

}  // namespace

const OperatorSpec mantiuk06{
    .name = "mantiuk06",
    .summary = "contrast mapping / equalisation in a perceptual contrast pyramid (Mantiuk et al. 2006)",
    .description =
        "Gradients of log10 luminance on every level of a Gaussian pyramid go through the transducer "
        "(JND response computed from the paper's discrimination threshold), are scaled by --factor "
        "(or histogram-equalised) and go back; the log luminance whose gradients on all levels match "
        "them in weighted least squares is found by preconditioned conjugate gradients to --tolerance; "
        "its 0.1 and 99.9 percentiles map to 1/200 and 1. Colour by ratio^s.",
    .reference = "R. Mantiuk, K. Myszkowski, H.-P. Seidel, A Perceptual Framework for Contrast Processing "
                 "of High Dynamic Range Images, ACM TAP 3(3) 2006",
    .output = OutputKind::display_linear,
    .params = mantiuk06_params,
    .apply = [](Image img, const ParamValues& v) {
        return tmo::mantiuk06(std::move(img),
                              {.factor = real(v, "factor"),
                               .contrast_equalization = v.flag("contrast-equalization"),
                               .detail = real(v, "detail"),
                               .tolerance = real(v, "tolerance"),
                               .max_iterations = static_cast<int>(v.number("max-iterations")),
                               .color = color_params(v)});
    },
    // Measured: 562 MB peak for the whole run on 8.4 MP (image 12 B/px + ~55 B/px of pyramids,
    // weights and CG vectors).
    .work_bytes_per_pixel = 60,
};

const OperatorSpec durand02{
    .name = "durand02",
    .summary = "base/detail decomposition with a bilateral filter (Durand & Dorsey)",
    .description =
        "log10 luminance l = B + D with the base B = bilateral(l) (bilateral grid) and the detail D; "
        "l_out = (B - B_max) c + D with c = log10(contrast) / (B_max - B_min) (at most 1), B_min and "
        "B_max the 1st and 99.5th percentiles of B: the base spans contrast:1 and its top maps to 1. "
        "Colour by ratio^s or Mantiuk 2009 with c as the contrast.",
    .reference = "F. Durand, J. Dorsey, Fast Bilateral Filtering for the Display of High-Dynamic-Range "
                 "Images, ACM TOG 21(3) 2002; J. Chen, S. Paris, F. Durand, Real-time Edge-Aware Image "
                 "Processing with the Bilateral Grid, SIGGRAPH 2007",
    .output = OutputKind::display_linear,
    .params = durand02_params,
    .apply = [](Image img, const ParamValues& v) {
        return tmo::durand02(std::move(img), {.contrast = real(v, "contrast"),
                                   .sigma_spatial = optional_real(v, "sigma-spatial"),
                                   .sigma_range = real(v, "sigma-range"),
                                   .color = color_params(v)});
    },
    // Measured: 203 MB peak for the whole run on 8.4 MP to PNG (image 12 B/px, luminance, log
    // and base planes; the bilateral grid is small at the default sigma).
    .work_bytes_per_pixel = 24,
};

}  // namespace hdrtone::specs
