// SPDX-License-Identifier: MIT
// Registry entry of Mantiuk 2008. Defaults come from Mantiuk08Params and DisplayModel, so they
// are written once. On the command line a display is a preset with optional overrides, which
// Mantiuk08Options holds; the tone curve leaves through the ToneMapReport (the command line
// prints it with --print-curve and draws it with --plot-curve FILE). It splits into statistics
// and a row map (mantiuk08_split.cpp), so it streams.

#include <algorithm>
#include <array>
#include <optional>
#include <sstream>
#include <utility>

#include "hdrtone/error.hpp"
#include "hdrtone/tmo/mantiuk08.hpp"
#include "tmo/mantiuk08_model.hpp"
#include "tmo/spec_helpers.hpp"
#include "tmo/specs.hpp"

namespace hdrtone::specs {

namespace {

constexpr tmo::Mantiuk08Params defaults{};
constexpr std::string_view from_display = "from --display";

// The command line's form of Mantiuk08Params: a display preset (the index of its name in
// display_preset_names()) with optional overrides, and the viewing geometry as --ppd or as a
// screen height and distance.
struct Mantiuk08Options {
    std::size_t display = 1;  // "lcd"; checked against the names in mantiuk08_params()
    std::optional<double> display_gamma, display_peak, display_black, display_reflectivity, ambient;
    double ppd = defaults.pixels_per_degree;
    std::optional<double> viewing_distance, screen_height;
    double contrast = defaults.contrast;
    double saturation = defaults.saturation;
    std::optional<double> white_y;
    double scene_adaptation = defaults.scene_adaptation;
    bool pfstmo_statistics = false;
};

using O = Mantiuk08Options;

ParamSpec display_spec() {
    ParamSpec spec{.name = "display",
                   .type = ParamType::choice,
                   .help = "display preset: gamma, peak, black, reflectivity and ambient light",
                   .choices = tmo::display_preset_names()};
    spec.default_choice = spec.choices[O{}.display];
    spec.assign = [](void* p, const ParamValues& v, const ParamSpec& self) {
        const auto names = self.choices;
        const auto at = std::find(names.begin(), names.end(), v.choice(self.name));
        static_cast<O*>(p)->display = static_cast<std::size_t>(at - names.begin());
    };
    spec.owner = &decl::type_tag<O>;
    return spec;
}

const std::array<ParamSpec, 14>& mantiuk08_params() {
    static const std::array<ParamSpec, 14> params{{
        display_spec(),
        param<&O::display_gamma>({.name = "display-gamma", .help = "display gamma",
                                  .auto_default = from_display, .min = 0, .max = 10, .min_exclusive = true}),
        param<&O::display_peak>({.name = "display-peak", .help = "display luminance of white", .unit = "cd/m^2",
                                 .auto_default = from_display, .min = 0, .min_exclusive = true}),
        param<&O::display_black>({.name = "display-black", .help = "display luminance of black (dark room)",
                                  .unit = "cd/m^2", .auto_default = from_display, .min = 0}),
        param<&O::display_reflectivity>({.name = "display-reflectivity",
                                         .help = "fraction of ambient light the screen reflects",
                                         .auto_default = from_display, .min = 0, .max = 1}),
        param<&O::ambient>({.name = "ambient", .help = "ambient illuminance on the screen", .unit = "lux",
                            .auto_default = from_display, .min = 0}),
        param<&O::ppd>({.name = "ppd", .help = "viewing geometry: image pixels per visual degree",
                        .unit = "pixels/degree", .min = 0, .min_exclusive = true}),
        param<&O::viewing_distance>({.name = "viewing-distance",
                                     .help = "with --screen-height, instead of --ppd: distance to the screen, whose "
                                             "height shows the image's height",
                                     .unit = "same unit as --screen-height", .auto_default = "use --ppd",
                                     .min = 0, .min_exclusive = true}),
        param<&O::screen_height>({.name = "screen-height",
                                  .help = "height of the image on the screen (with --viewing-distance)",
                                  .auto_default = "use --ppd", .min = 0, .min_exclusive = true}),
        param<&O::contrast>({.name = "contrast", .help = "contrast enhancement e: scene contrasts times e (1.15 = +15 %)",
                             .min = 0, .max = 10, .min_exclusive = true}),
        param<&O::saturation>(saturation_spec),
        param<&O::white_y>({.name = "white-y", .help = "scene luminance shown as display white",
                            .unit = "scene units", .auto_default = "none: the curve's top is the image's maximum",
                            .min = 0, .min_exclusive = true}),
        param<&O::scene_adaptation>({.name = "scene-adaptation",
                                     .help = "adaptation luminance of the scene-side visual model",
                                     .unit = "cd/m^2", .min = 0, .min_exclusive = true}),
        param<&O::pfstmo_statistics>({.name = "pfstmo-statistics",
                                      .help = "reproduce pfstmo 2.2.0's statistics (its ~gradient_exist bug), for "
                                              "comparisons"}),
    }};
    return params;
}

constexpr std::array mantiuk08_tunables{TunableParam{"contrast", 0.5, 2.0, true}};

// The parameters for an image `height` rows tall (--viewing-distance with --screen-height sets
// the pixels per degree from it).
tmo::Mantiuk08Params library_params(int height, const O& o) {
    tmo::Mantiuk08Params p;
    p.display = tmo::display_preset(tmo::display_preset_names()[o.display]);
    if (o.display_gamma) p.display.gamma = *o.display_gamma;
    if (o.display_peak) p.display.peak = *o.display_peak;
    if (o.display_black) p.display.black = *o.display_black;
    if (o.display_reflectivity) p.display.reflectivity = *o.display_reflectivity;
    if (o.ambient) p.display.ambient = *o.ambient;
    if (!(p.display.black < p.display.peak))
        throw UsageError("mantiuk08: the display's black (" + std::to_string(p.display.black) +
                         " cd/m^2) must be below its peak (" + std::to_string(p.display.peak) +
                         " cd/m^2)");
    if (o.viewing_distance.has_value() != o.screen_height.has_value())
        throw UsageError("mantiuk08: --viewing-distance and --screen-height go together");
    p.pixels_per_degree =
        o.viewing_distance
            ? tmo::pixels_per_degree(std::max(height, 1), *o.screen_height, *o.viewing_distance)
            : o.ppd;
    p.contrast = o.contrast;
    p.saturation = o.saturation;
    p.white_y = o.white_y;
    p.scene_adaptation = o.scene_adaptation;
    p.pfstmo_statistics = o.pfstmo_statistics;
    return p;
}

Image run(Image image, const O& o, ToneMapReport& report) {
    const tmo::Mantiuk08Params params = library_params(image.height(), o);
    tmo::Mantiuk08Result result = tmo::mantiuk08_with_curve(std::move(image), params);
    report.curve_table = tmo::tone_curve_table(result.curve, params.display);
    report.curve_plot = [curve = std::move(result.curve), display = params.display](int w, int h) {
        return tmo::plot_tone_curve(curve, display, w, h);
    };
    return std::move(result.image);
}

// The split's statistics (mantiuk08_split.cpp): the tone curve, node by node.
constexpr int nodes = tmo::m08::node_count;
constexpr auto display_names = numbered_names<nodes>("log_display_");
constexpr auto exponent_names = numbered_names<nodes>("saturation_");
constexpr auto mantiuk08_stats = [] {
    std::array<StatSpec, tmo::mantiuk08_stat_count> specs{};
    for (int i = 0; i < nodes; ++i) {
        specs[i] = {.name = display_names[i],
                    .help = "the tone curve: log10 display luminance at node i (log10 scene luminance -8 + 0.1 i)"};
        specs[nodes + i] = {.name = exponent_names[i], .help = "the colour exponent s from node i to the next"};
    }
    specs[2 * nodes] = {.name = "first_used", .help = "the first node of the image's range"};
    specs[2 * nodes + 1] = {.name = "last_used", .help = "the last node of the image's range"};
    specs[2 * nodes + 2] = {.name = "iterations", .help = "iterations of the curve optimisation"};
    return specs;
}();

}  // namespace

const OperatorSpec mantiuk08 = typed_split<Mantiuk08Options>(typed_operator<Mantiuk08Options>({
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
    .scope = Scope::global,
    .has_curve = true,
    .params = mantiuk08_params(),
    .tunables = mantiuk08_tunables,
    .stats = mantiuk08_stats,
}, [](Image img, const Mantiuk08Options& o, ToneMapReport& report) { return run(std::move(img), o, report); }),
    [](const Mantiuk08Options& o, int w, int h) { return tmo::mantiuk08_gatherer(library_params(h, o), w, h); },
    [](std::span<const double> s, const Mantiuk08Options& o) {
        return tmo::mantiuk08_mapper(s, library_params(1, o).display);
    });

}  // namespace hdrtone::specs
