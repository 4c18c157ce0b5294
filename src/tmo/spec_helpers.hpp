// SPDX-License-Identifier: MIT
#pragma once
// Pieces shared by registry entries: the colour re-application parameters of luminance
// operators and the absolute-luminance calibration, declared once with one meaning and one range for every operator that has them.

#include <array>
#include <cstddef>
#include <string_view>

#include "core/param_decl.hpp"
#include "hdrtone/tmo/color_params.hpp"
#include "tmo/operator_decl.hpp"
#include "tmo/splits.hpp"

namespace hdrtone::specs {

inline constexpr std::array<std::string_view, 2> color_mode_names{"ratio", "mantiuk09"};

inline constexpr ParamSpec saturation_spec{
    .name = "saturation",
    .help = "colour saturation s: C_out = (C / L)^s L_out (with mantiuk09, s multiplies its "
            "contrast-dependent exponent); 1 keeps the input's ratios, 0 is grey",
    .min = 0,
    .max = 4,
};

// --saturation and --color, bound to the ColorParams member at Path of the operator's struct.
template <auto... Path>
constexpr ParamSpec saturation_param() {
    return param<Path..., &ColorParams::saturation>(saturation_spec);
}
// --luminance-scale, the calibration of the operators that model the eye's response to
// absolute luminance, bound to the float member at Path.
template <auto... Path>
constexpr ParamSpec luminance_scale_param() {
    return param<Path...>({.name = "luminance-scale",
                           .help = "cd/m^2 per input unit; the default 179 (Radiance's luminous "
                                   "efficacy) turns an RGBE file's radiance (W/(sr m^2)) into "
                                   "luminance; 1 for input already in cd/m^2",
                           .min = 0, .max = 1e9, .min_exclusive = true});
}
template <auto... Path>
constexpr ParamSpec color_param() {
    return param<Path..., &ColorParams::mode>({
        .name = "color",
        .help = "colour re-application: plain ratio, or Mantiuk et al. 2009 (s follows the local "
                "contrast compression, times --saturation)",
        .choices = color_mode_names,
    });
}

// Names "<prefix>0" .. "<prefix>N-1" in fixed storage, for statistics that are one number per
// bin or node (StatSpec::name views them): constexpr auto names = numbered_names<150>("bin_").
template <std::size_t N, std::size_t Size = 24>
struct NumberedNames {
    std::array<std::array<char, Size>, N> text{};
    std::array<std::size_t, N> length{};
    constexpr std::string_view operator[](std::size_t k) const { return {text[k].data(), length[k]}; }
};
template <std::size_t N, std::size_t Size = 24>
constexpr NumberedNames<N, Size> numbered_names(std::string_view prefix) {
    NumberedNames<N, Size> names;
    for (std::size_t k = 0; k < N; ++k) {
        auto& n = names.text[k];
        std::size_t at = 0;
        for (char c : prefix) n[at++] = c;
        char digits[20]{};
        std::size_t count = 0;
        for (std::size_t v = k; count == 0 || v > 0; v /= 10) digits[count++] = static_cast<char>('0' + v % 10);
        while (count > 0) n[at++] = digits[--count];
        names.length[k] = at;
    }
    return names;
}

// The statistics of luminance_gatherer (tmo/luminance_stats.hpp), in its order.
inline constexpr std::array<StatSpec, 4> luminance_stat_specs{{
    {.name = "log_average", .help = "log-average luminance exp(mean(ln(delta + L)))", .luminance = true},
    {.name = "max", .help = "the largest luminance", .luminance = true},
    {.name = "min_positive", .help = "the smallest positive luminance", .luminance = true},
    {.name = "mean", .help = "the mean luminance", .luminance = true},
}};

}  // namespace hdrtone::specs
