// SPDX-License-Identifier: MIT
#pragma once
// Mantiuk, Daly, Kerofsky 2008, "Display Adaptive Tone Mapping" (ACM TOG 27(3), article 68).
// A global tone curve, piecewise linear in log10-log10 with nodes every 0.1 log10 units, chosen
// by a quadratic program so that the contrasts the eye sees on the given display match the
// scene's as well as the display's range allows, weighted by how often each contrast occurs.
// Colour: Mantiuk, Mantiuk, Tomaszewska, Heidrich 2009, "Color Correction for Tone Mapping".
// The result is display-encoded: pixel values for the display model, no further curve.
//
//   auto out = hdrtone::tmo::mantiuk08(img, {.display =
//   hdrtone::tmo::display_preset("lcd_bright")});

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

// The gamma-gain-black-ambient display (paper, section 4):
//   L_d(v) = (peak - black) v^gamma + black + reflectivity / pi * ambient      [cd/m^2]
struct DisplayModel {
    double gamma = 2.2;
    double peak = 200;           // cd/m^2, luminance of white (v = 1) in a dark room
    double black = 0.8;          // cd/m^2, luminance of black (v = 0) in a dark room
    double reflectivity = 0.01;  // k, fraction of the ambient light the screen reflects
    double ambient = 60;         // E_amb, lux, illuminance on the screen

    double reflected() const;                    // k / pi * E_amb, cd/m^2
    double luminance(double pixel_value) const;  // L_d(v), v clamped to [0, 1]
    double pixel_value(double luminance) const;  // inverse of L_d, clamped to [0, 1]
    double min_luminance() const { return luminance(0); }
    double max_luminance() const { return luminance(1); }
};

// Named displays: lcd_office, lcd (the default), lcd_bright, crt.
std::span<const std::string_view> display_preset_names();
// The preset called `name`; nullopt when there is none.
std::optional<DisplayModel> find_display_preset(std::string_view name);
// The preset called `name`; throws std::invalid_argument naming the presets when there is none.
DisplayModel display_preset(std::string_view name);

// Pixels per visual degree of a screen whose height shows `vertical_pixels`, viewed from
// `distance` (in the same unit as `screen_height`).
double pixels_per_degree(double vertical_pixels, double screen_height, double distance);

struct Mantiuk08Params {
    DisplayModel display{};
    double pixels_per_degree = 30;   // viewing geometry: sets the bands and their frequencies
    double contrast = 1;             // e: scene contrasts are multiplied by it (1.15 = +15 %)
    double saturation = 1;           // multiplies the Mantiuk09 colour exponent; 0 = grey
    std::optional<double> white_y;   // scene luminance shown as display white; nullopt: none
    double scene_adaptation = 1000;  // cd/m^2, adaptation luminance of the scene-side CSF
    // Reproduces pfstmo 2.2.0's statistics: its `if (~gradient_exist)` adds the +-1 "fake
    // gradient" counts to every background bin (the paper: only to bins without contrast),
    // and its neighbour loop skips the +0.7 contrast bin. For validation against pfstmo.
    bool pfstmo_statistics = false;
};

// The tone curve: for each node, log10 scene luminance x, log10 display luminance y and the
// colour exponent s (Mantiuk09) used between this node and the next.
struct ToneCurve {
    std::vector<double> log_scene;
    std::vector<double> log_display;
    std::vector<double> saturation;
    int first_used = 0;  // the nodes between first_used and last_used span the image's range
    int last_used = 0;
    int iterations = 0;  // outer (relinearisation) iterations of the optimisation

    // y(x) by linear interpolation in log-log, constant outside the nodes.
    double log_display_at(double log_scene_luminance) const;
    double saturation_at(double log_scene_luminance) const;
};

struct Mantiuk08Result {
    Image image;  // display-encoded pixel values in [0, 1]
    ToneCurve curve;
};

Mantiuk08Result mantiuk08_with_curve(Image image, const Mantiuk08Params& params = {});
Image mantiuk08(Image image, const Mantiuk08Params& params = {});

// The curve as a table, one node per line (from first_used to last_used): log10 scene
// luminance, log10 display luminance, display luminance in cd/m^2, pixel value, colour exponent.
std::string tone_curve_table(const ToneCurve& curve, const DisplayModel& display);
// The curve drawn into an image (white background, axes with a grid every log10 unit, the curve
// in blue, the display range in grey): x = log10 scene luminance, y = log10 display luminance.
Image plot_tone_curve(const ToneCurve& curve, const DisplayModel& display, int width = 640,
                      int height = 480);

}  // namespace hdrtone::tmo
