// SPDX-License-Identifier: MIT
// Mantiuk 2008, the display model (paper section 4, eq. 4: gamma-gain-black-ambient), its
// presets and the viewing geometry.

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hdrtone/tmo/mantiuk08.hpp"

namespace hdrtone::tmo {

namespace {

struct Preset {
    std::string_view name;
    DisplayModel model;
};

// The displays of the paper's examples (as pfstmo names them).
constexpr std::array<Preset, 4> presets{{
    {"lcd_office", {.gamma = 2.2, .peak = 100, .black = 0.8, .reflectivity = 0.01, .ambient = 400}},
    {"lcd", {.gamma = 2.2, .peak = 200, .black = 0.8, .reflectivity = 0.01, .ambient = 60}},
    {"lcd_bright", {.gamma = 2.6, .peak = 500, .black = 0.5, .reflectivity = 0.01, .ambient = 10}},
    {"crt", {.gamma = 2.2, .peak = 80, .black = 1, .reflectivity = 0.02, .ambient = 60}},
}};

constexpr std::array<std::string_view, 4> preset_names{"lcd_office", "lcd", "lcd_bright", "crt"};

}  // namespace

double DisplayModel::reflected() const { return reflectivity / std::numbers::pi * ambient; }

double DisplayModel::luminance(double v) const {
    v = std::clamp(v, 0.0, 1.0);
    return (peak - black) * std::pow(v, gamma) + black + reflected();
}

double DisplayModel::pixel_value(double l) const {
    const double offset = black + reflected();
    const double v = (l - offset) / (peak - black);
    if (!(v > 0)) return 0;
    if (v >= 1) return 1;
    return std::pow(v, 1 / gamma);
}

std::span<const std::string_view> display_preset_names() { return preset_names; }

std::optional<DisplayModel> find_display_preset(std::string_view name) {
    for (const Preset& p : presets)
        if (p.name == name) return p.model;
    return std::nullopt;
}

DisplayModel display_preset(std::string_view name) {
    if (auto m = find_display_preset(name)) return *m;
    std::string known;
    for (auto n : preset_names) known += (known.empty() ? "" : ", ") + std::string(n);
    throw std::invalid_argument("unknown display \"" + std::string(name) + "\" (known: " + known +
                                ")");
}

double pixels_per_degree(double vertical_pixels, double screen_height, double distance) {
    // The screen's height subtends 2 atan(h / 2d) degrees.
    const double degrees = 2 * std::atan(0.5 * screen_height / distance) * 180 / std::numbers::pi;
    return vertical_pixels / degrees;
}

}  // namespace hdrtone::tmo
