// SPDX-License-Identifier: MIT
// Registry entries of the local contrast operators built on edge-aware filtering and contrast
// pyramids: Durand & Dorsey 2002 and Mantiuk, Myszkowski & Seidel 2006. Defaults come from the
// parameter structs.

#include <array>
#include <utility>

#include "hdrtone/tmo/durand02.hpp"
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

}  // namespace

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
    .work_bytes_per_pixel = 24,
};

}  // namespace hdrtone::specs
