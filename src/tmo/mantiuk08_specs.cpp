// SPDX-License-Identifier: MIT
// Registry entry of Mantiuk 2008. Defaults come from Mantiuk08Params and DisplayModel, so they
// are written once. The curve leaves the operator through Mantiuk08Result; this entry prints
// it (--print-curve, to stderr so it never mixes with an image written to stdout) or draws it
// (--plot-curve FILE) when asked.

#include <array>
#include <cmath>
#include <iostream>
#include <utility>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/tmo/mantiuk08.hpp"
#include "tmo/specs.hpp"

namespace hdrtone::specs {

namespace {

constexpr tmo::Mantiuk08Params defaults{};
constexpr std::string_view from_display = "from --display";

const std::array<ParamSpec, 16>& mantiuk08_params() {
    static const std::array<ParamSpec, 16> params{{
        {.name = "display",
         .type = ParamType::choice,
         .help = "display preset: gamma, peak, black, reflectivity and ambient light",
         .choices = tmo::display_preset_names(),
         .default_choice = "lcd"},
        {.name = "display-gamma",
         .help = "display gamma",
         .auto_default = from_display,
         .min = 0,
         .max = 10,
         .min_exclusive = true},
        {.name = "display-peak",
         .help = "display luminance of white",
         .unit = "cd/m^2",
         .auto_default = from_display,
         .min = 0,
         .min_exclusive = true},
        {.name = "display-black",
         .help = "display luminance of black (dark room)",
         .unit = "cd/m^2",
         .auto_default = from_display,
         .min = 0},
        {.name = "display-reflectivity",
         .help = "fraction of ambient light the screen reflects",
         .auto_default = from_display,
         .min = 0,
         .max = 1},
        {.name = "ambient",
         .help = "ambient illuminance on the screen",
         .unit = "lux",
         .auto_default = from_display,
         .min = 0},
        {.name = "ppd",
         .help = "viewing geometry: image pixels per visual degree",
         .unit = "pixels/degree",
         .default_value = defaults.pixels_per_degree,
         .min = 0,
         .min_exclusive = true},
        {.name = "viewing-distance",
         .help = "with --screen-height, instead of --ppd: distance to the screen, whose height "
                 "shows the image's height",
         .unit = "same unit as --screen-height",
         .auto_default = "use --ppd",
         .min = 0,
         .min_exclusive = true},
        {.name = "screen-height",
         .help = "height of the image on the screen (with --viewing-distance)",
         .auto_default = "use --ppd",
         .min = 0,
         .min_exclusive = true},
        {.name = "contrast",
         .help = "contrast enhancement e: scene contrasts times e (1.15 = +15 %)",
         .default_value = defaults.contrast,
         .min = 0,
         .max = 10,
         .min_exclusive = true},
        {.name = "saturation",
         .help = "colour saturation (1 keeps the appearance, Mantiuk 2009)",
         .default_value = defaults.saturation,
         .min = 0,
         .max = 2},
        {.name = "white-y",
         .help = "scene luminance shown as display white",
         .unit = "scene units",
         .auto_default = "none: the curve's top is the image's maximum",
         .min = 0,
         .min_exclusive = true},
        {.name = "scene-adaptation",
         .help = "adaptation luminance of the scene-side visual model",
         .unit = "cd/m^2",
         .default_value = defaults.scene_adaptation,
         .min = 0,
         .min_exclusive = true},
        {.name = "print-curve",
         .type = ParamType::flag,
         .help = "print the tone curve as a table to stderr"},
        {.name = "plot-curve",
         .type = ParamType::text,
         .help = "draw the tone curve into this image file (format by extension)",
         .auto_default = "none",
         .text_syntax = "FILE"},
        {.name = "pfstmo-statistics",
         .type = ParamType::flag,
         .help = "reproduce pfstmo 2.2.0's statistics (its ~gradient_exist bug), for comparisons"},
    }};
    return params;
}

tmo::Mantiuk08Params read_params(const Image& image, const ParamValues& v) {
    tmo::Mantiuk08Params p;
    p.display = tmo::display_preset(v.choice("display"));
    if (auto x = v.optional_number("display-gamma")) p.display.gamma = *x;
    if (auto x = v.optional_number("display-peak")) p.display.peak = *x;
    if (auto x = v.optional_number("display-black")) p.display.black = *x;
    if (auto x = v.optional_number("display-reflectivity")) p.display.reflectivity = *x;
    if (auto x = v.optional_number("ambient")) p.display.ambient = *x;
    if (!(p.display.black < p.display.peak))
        throw UsageError("mantiuk08: the display's black (" + std::to_string(p.display.black) +
                         " cd/m^2) must be below its peak (" + std::to_string(p.display.peak) +
                         " cd/m^2)");
    const auto distance = v.optional_number("viewing-distance");
    const auto screen = v.optional_number("screen-height");
    if (distance.has_value() != screen.has_value())
        throw UsageError("mantiuk08: --viewing-distance and --screen-height go together");
    p.pixels_per_degree =
        distance ? tmo::pixels_per_degree(std::max(image.height(), 1), *screen, *distance)
                 : v.number("ppd");
    p.contrast = v.number("contrast");
    p.saturation = v.number("saturation");
    p.white_y = v.optional_number("white-y").value_or(0);
    p.scene_adaptation = v.number("scene-adaptation");
    p.pfstmo_statistics = v.flag("pfstmo-statistics");
    return p;
}

Image apply(Image image, const ParamValues& v) {
    const tmo::Mantiuk08Params params = read_params(image, v);
    tmo::Mantiuk08Result result = tmo::mantiuk08_with_curve(std::move(image), params);
    if (v.flag("print-curve"))
        std::cerr << tmo::tone_curve_table(result.curve, params.display) << std::flush;
    if (const std::string& plot = v.text("plot-curve"); !plot.empty())
        write_image(plot, tmo::plot_tone_curve(result.curve, params.display),
                    {.range = Range::ldr});
    return std::move(result.image);
}

}  // namespace

const OperatorSpec mantiuk08{
    .name = "mantiuk08",
    .summary = "display adaptive tone mapping (Mantiuk, Daly, Kerofsky 2008)",
    .description =
        "A global tone curve, piecewise linear in log-log, optimised so that the contrasts seen "
        "on the chosen display match the scene's (a visual model: contrast transducer and CSF, "
        "weighted by the image's contrast statistics), within the display's range including "
        "ambient reflections. Colour by the Mantiuk 2009 correction. The output is the display's "
        "pixel values (its inverse display model is applied).",
    .reference =
        "R. Mantiuk, S. Daly, L. Kerofsky, \"Display Adaptive Tone Mapping\", ACM TOG 27(3), "
        "SIGGRAPH 2008; colour: Mantiuk et al., \"Color Correction for Tone Mapping\", "
        "Eurographics 2009",
    .output = OutputKind::display_encoded,
    .params = mantiuk08_params(),
    .apply = apply,
};

}  // namespace hdrtone::specs
