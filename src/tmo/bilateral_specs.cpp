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

using tmo::Durand02Params, tmo::Mantiuk06Params;

constexpr std::array durand02_params{
    param<&Durand02Params::contrast>({
        .name = "contrast",
        .help = "output contrast of the base layer as a plain ratio (the paper's 5:1); pfstmo's and "
                "Luminance HDR's base contrast 5 is in natural-log units, i.e. a ratio of e^5 = 148",
        .min = 1, .max = 1e6, .min_exclusive = true}),
    param<&Durand02Params::sigma_spatial>({
        .name = "sigma-spatial", .help = "spatial sigma of the bilateral filter", .unit = "pixels",
        .auto_default = "2 % of the larger image side (the paper's choice)", .min = 0.5, .max = 1000}),
    param<&Durand02Params::sigma_range>({
        .name = "sigma-range",
        .help = "range sigma of the bilateral filter, kernel exp(-d^2 / (2 sigma^2)) on log10 luminance "
                "(pfstmo's -r in ln units without the 2: divide it by 3.26)",
        .unit = "decades", .min = 0.01, .max = 10}),
    saturation_param<&Durand02Params::color>(),
    color_param<&Durand02Params::color>(),
};

constexpr std::array mantiuk06_params{
    param<&Mantiuk06Params::factor>({
        .name = "factor",
        .help = "contrast mapping: the responses (JNDs) are multiplied by it; with --contrast-equalization "
                "the equalised responses are scaled by it (lower: stronger compression)",
        .min = 0, .max = 1, .min_exclusive = true}),
    param<&Mantiuk06Params::contrast_equalization>({
        .name = "contrast-equalization",
        .help = "histogram-equalise the contrast responses of all pyramid levels instead of scaling them"}),
    param<&Mantiuk06Params::detail>({
        .name = "detail",
        .help = "contrasts are multiplied by it before the transducer and divided after its inverse "
                "(above 1: strong edges compressed more); 1 is the paper",
        .min = 0.1, .max = 10}),
    param<&Mantiuk06Params::tolerance>({
        .name = "tolerance", .help = "stop the conjugate-gradient solve at ||b - A x|| <= tolerance ||b||",
        .min = 1e-7, .max = 0.1}),
    saturation_param<&Mantiuk06Params::color>(),
    color_param<&Mantiuk06Params::color>(),
    param<&Mantiuk06Params::max_iterations>({
        .name = "max-iterations",
        .help = "safety cap on the solver's iterations (a warning-free run converges well before it)",
        .min = 1, .max = 100000}),
};

constexpr std::array durand02_tunables{TunableParam{"contrast", 2, 50, true}};
constexpr std::array mantiuk06_tunables{TunableParam{"factor", 0.03, 0.6, true}};

}  // namespace

const OperatorSpec mantiuk06 = typed_operator<Mantiuk06Params>({
    .name = "mantiuk06",
    .summary = "contrast mapping / equalisation in a perceptual contrast pyramid (Mantiuk et al. 2006)",
    .description =
        "Gradients of log10 luminance on every level of a Gaussian pyramid go through the transducer "
        "(JND response computed from the paper's discrimination threshold), are scaled by --factor "
        "(or histogram-equalised) and go back; the log luminance whose gradients on all levels match "
        "them in weighted least squares is found by preconditioned conjugate gradients to --tolerance; "
        "its 0.1-99.9 percentile range spans 2.3 decades (200:1) and its 99.5th percentile maps to 1. Colour by ratio^s.",
    .reference = "R. Mantiuk, K. Myszkowski, H.-P. Seidel, A Perceptual Framework for Contrast Processing "
                 "of High Dynamic Range Images, ACM TAP 3(3) 2006",
    .output = OutputKind::display_linear,
    .scope = Scope::local,
    .params = mantiuk06_params,
    .tunables = mantiuk06_tunables,
    // Measured: 562 MB peak for the whole run on 8.4 MP (image 12 B/px + ~55 B/px of pyramids,
    // weights and CG vectors).
    .work_bytes_per_pixel = 60,
}, [](Image img, const Mantiuk06Params& p) { return tmo::mantiuk06(std::move(img), p); });

const OperatorSpec durand02 = typed_operator<Durand02Params>({
    .name = "durand02",
    .summary = "base/detail decomposition with a bilateral filter (Durand & Dorsey)",
    .description =
        "log10 luminance l = B + D with the base B = bilateral(l) (bilateral grid) and the detail D; "
        "l_out = (B - B_max) c + D with c = log10(contrast) / (B_max - B_min) (at most 1), B_min and "
        "B_max the 1st and 99.5th percentiles of B: the base spans contrast:1, and the result's 99.9th percentile maps to 1. "
        "Colour by ratio^s or Mantiuk 2009 with c as the contrast.",
    .reference = "F. Durand, J. Dorsey, Fast Bilateral Filtering for the Display of High-Dynamic-Range "
                 "Images, ACM TOG 21(3) 2002; J. Chen, S. Paris, F. Durand, Real-time Edge-Aware Image "
                 "Processing with the Bilateral Grid, SIGGRAPH 2007",
    .output = OutputKind::display_linear,
    .scope = Scope::local,
    .params = durand02_params,
    .tunables = durand02_tunables,
    // Measured: 203 MB peak for the whole run on 8.4 MP to PNG (image 12 B/px, luminance, log
    // and base planes; the bilateral grid is small at the default sigma).
    .work_bytes_per_pixel = 28,  // at least the local floor of tests/tmo/invalid_values_test.cpp
}, [](Image img, const Durand02Params& p) { return tmo::durand02(std::move(img), p); });

}  // namespace hdrtone::specs
