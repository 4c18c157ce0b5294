// SPDX-License-Identifier: MIT
#pragma once
// Pieces shared by the registry entries of luminance operators: the colour re-application
// parameters (declared once for every operator that uses apply_color) and value readers.

#include <array>
#include <optional>
#include <string_view>

#include "hdrtone/color_transfer.hpp"
#include "hdrtone/registry.hpp"

namespace hdrtone::specs {

inline constexpr std::array<std::string_view, 2> color_mode_names{"ratio", "mantiuk09"};

inline constexpr ParamSpec saturation_param{
    .name = "saturation",
    .help = "colour saturation s: C_out = (C / L)^s L_out; 1 keeps the input's ratios",
    .default_value = ColorParams{}.saturation,
    .min = 0,
    .max = 4,
    .min_exclusive = true,
};
inline constexpr ParamSpec color_param{
    .name = "color",
    .type = ParamType::choice,
    .help = "colour re-application: plain ratio, or Mantiuk et al. 2009 (s follows the local "
            "contrast compression, times --saturation)",
    .choices = color_mode_names,
    .default_choice = "ratio",
};

inline ColorParams color_params(const ParamValues& v) {
    return {.mode = v.choice("color") == "mantiuk09" ? ColorMode::mantiuk09 : ColorMode::ratio,
            .saturation = static_cast<float>(v.number("saturation"))};
}

inline float real(const ParamValues& v, std::string_view name) { return static_cast<float>(v.number(name)); }

inline std::optional<float> optional_real(const ParamValues& v, std::string_view name) {
    if (auto n = v.optional_number(name)) return static_cast<float>(*n);
    return std::nullopt;
}

}  // namespace hdrtone::specs
