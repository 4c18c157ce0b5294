// SPDX-License-Identifier: MIT
// Registry entries of the visual-model and histogram operators of issue 13: Mai 2011, Kim &
// Kautz 2008, van Hateren 2006, Ferwerda 1996, Pattanaik 2000. Defaults come from the
// parameter structs.

#include <array>
#include <span>
#include <string_view>
#include <utility>

#include "hdrtone/tmo/ferwerda96.hpp"
#include "hdrtone/tmo/kimkautz08.hpp"
#include "hdrtone/tmo/mai11.hpp"
#include "hdrtone/tmo/pattanaik00.hpp"
#include "hdrtone/tmo/vanhateren06.hpp"
#include "tmo/spec_helpers.hpp"
#include "tmo/specs.hpp"

namespace hdrtone::specs {

namespace {

using tmo::Ferwerda96Params, tmo::KimKautz08Params, tmo::Mai11Params, tmo::Pattanaik00Params,
    tmo::VanHateren06Params;

constexpr std::array kimkautz08_params{
    param<&KimKautz08Params::c1>({.name = "c1",
                                  .help = "fall-off c1: the Gaussian around the mean log luminance has sigma = "
                                          "(log range) / c1; larger keeps less of the mid-tones uncompressed",
                                  .min = 0, .max = 10, .min_exclusive = true}),
    param<&KimKautz08Params::c2>({.name = "c2",
                                  .help = "compression c2 of log luminance around the mean (an 8-bit image's log "
                                          "range over the display's); larger is more contrast",
                                  .min = 0, .max = 5, .min_exclusive = true}),
};

constexpr std::array vanhateren06_params{
    param<&VanHateren06Params::pupil_area>({.name = "pupil-area",
                                            .help = "pupil area: the input (cd/m^2) times it is the retinal "
                                                    "illuminance in trolands; larger is brighter",
                                            .unit = "mm^2", .min = 0, .max = 1000, .min_exclusive = true}),
    luminance_scale_param<&VanHateren06Params::luminance_scale>(),
    saturation_param<&VanHateren06Params::color>(),
    color_param<&VanHateren06Params::color>(),
};

constexpr std::array ferwerda96_params{
    param<&Ferwerda96Params::display_max>({.name = "display-max",
                                           .help = "the display's maximum luminance L_dmax; the result is a "
                                                   "fraction of it",
                                           .unit = "cd/m^2", .min = 0, .max = 1e5, .min_exclusive = true}),
    param<&Ferwerda96Params::display_adaptation>({.name = "display-adaptation",
                                                  .help = "the viewer's adaptation luminance at the display L_da",
                                                  .unit = "cd/m^2", .auto_default = "display-max / 2",
                                                  .min = 0, .max = 1e5, .min_exclusive = true}),
    param<&Ferwerda96Params::world_adaptation>({.name = "world-adaptation",
                                                .help = "the scene's adaptation luminance L_wa (cd/m^2, after --luminance-scale)",
                                                .unit = "cd/m^2", .auto_default = "5 x the log-average luminance",
                                                .min = 0, .max = 1e9, .min_exclusive = true}),
    luminance_scale_param<&Ferwerda96Params::luminance_scale>(),
};

constexpr std::array pattanaik00_params{
    param<&Pattanaik00Params::cone>({.name = "cone",
                                     .help = "cone adaptation luminance A_cone (cd/m^2, after --luminance-scale)",
                                     .unit = "cd/m^2", .auto_default = "5 x the log-average luminance",
                                     .min = 0, .max = 1e9, .min_exclusive = true}),
    param<&Pattanaik00Params::rod>({.name = "rod",
                                    .help = "rod adaptation luminance A_rod (cd/m^2, after --luminance-scale)",
                                    .unit = "cd/m^2", .auto_default = "5 x the log-average luminance",
                                    .min = 0, .max = 1e9, .min_exclusive = true}),
    param<&Pattanaik00Params::local>({.name = "local",
                                      .help = "local adaptation: each pixel adapts to the edge-preserving mean "
                                              "of the 9x9 disc around it (Pattanaik & Yee 2002)"}),
    luminance_scale_param<&Pattanaik00Params::luminance_scale>(),
};

// mai11's statistics: the histogram, one count per bin, named "bin_0" .. "bin_149".
constexpr int mai11_bins = tmo::Mai11Curve::bins;
constexpr auto mai11_bin_names = numbered_names<mai11_bins>("bin_");
constexpr auto mai11_stats = [] {
    std::array<StatSpec, mai11_bins> specs{};
    for (int k = 0; k < mai11_bins; ++k) {
        specs[k] = {.name = mai11_bin_names[k],
                    .help = "pixels whose log10 luminance falls in this 0.1-decade bin, from -6"};
    }
    return specs;
}();

// kimkautz08's statistics, in the order of its gatherer (src/tmo/kimkautz08.cpp).
constexpr std::array<StatSpec, 5> kimkautz08_stats{{
    {.name = "log_mean", .help = "the mean mu of l = ln(L + 1e-6)"},
    {.name = "log_min", .help = "the smallest l"},
    {.name = "log_max", .help = "the largest l"},
    {.name = "low", .help = "the 1st percentile of L_d (rank floor(0.01 N)), mapped to 0", .luminance = true},
    {.name = "high", .help = "the 99th percentile of L_d (rank floor(0.99 N)), mapped to 1", .luminance = true},
}};

constexpr std::array kimkautz08_tunables{TunableParam{"c1", 0.5, 6, false}, TunableParam{"c2", 0.2, 1.5, false}};
constexpr std::array vanhateren06_tunables{TunableParam{"pupil-area", 1, 1000, true}};
constexpr std::array ferwerda96_tunables{TunableParam{"display-max", 10, 1000, true}};
constexpr std::array pattanaik00_tunables{TunableParam{"cone", 0.01, 1e4, true}};

}  // namespace

const OperatorSpec mai11 = typed_split<Mai11Params>(typed_operator<Mai11Params>({
    .name = "mai11",
    .summary = "tone curve minimising the 8-bit encoding error for the image's histogram, per channel",
    .description =
        "Histogram p_k of log10 luminance in 0.1-decade bins over [-6, 9] (values below 1e-5 count as "
        "1e-5); the curve rises by p_k^(1/3) / sum_j p_j^(1/3) over bin k (the closed-form MSE-optimal "
        "slopes of Mai et al., eq. 17), from 0 to 1, and maps log10 of every channel value. Made to feed "
        "an 8-bit codec, not to look pleasing.",
    .reference = "Z. Mai, H. Mansour, R. Mantiuk, P. Nasiopoulos, R. Ward, W. Heidrich, Optimizing a Tone "
                 "Curve for Backward-Compatible High Dynamic Range Image and Video Compression, IEEE TIP "
                 "20(6) 2011",
    .output = OutputKind::display_encoded,
    .scope = Scope::global,
    .work_bytes_per_pixel = 18,  // measured peak 21 B/px in all; the global floor is 30
    .stats = mai11_stats,
}, [](Image img, const Mai11Params& p) { return tmo::mai11(std::move(img), p); }),
    [](const Mai11Params&, int, int) { return tmo::mai11_gatherer(); },
    [](std::span<const double> s, const Mai11Params&) { return tmo::mai11_mapper(s); });

const OperatorSpec kimkautz08 = typed_split<KimKautz08Params>(typed_operator<KimKautz08Params>({
    .name = "kimkautz08",
    .summary = "consistent tone reproduction: Gaussian-weighted compression of log luminance",
    .description =
        "l = ln(L + 1e-6), mu its mean, d0 its range; k1 = ln(300 / 0.3) / d0, w = exp(-(l - mu)^2 / "
        "(2 (d0 / c1)^2)), L_d = exp(c2 ((1 - k1) w + k1) (l - mu) + mu); the 1st to 99th percentile of "
        "L_d is stretched to [0, 1]. Colour by ratio.",
    .reference = "M. H. Kim, J. Kautz, Consistent Tone Reproduction, Proc. IASTED Computer Graphics and "
                 "Imaging 2008",
    .output = OutputKind::display_linear,
    .scope = Scope::global,
    .params = kimkautz08_params,
    .tunables = kimkautz08_tunables,
    .work_bytes_per_pixel = 18,  // the global floor; the split's histograms are a fixed 1-8 MB
    .stats = kimkautz08_stats,
}, [](Image img, const KimKautz08Params& p) { return tmo::kimkautz08(std::move(img), p); }),
    [](const KimKautz08Params& p, int, int) { return tmo::kimkautz08_gatherer(p); },
    [](std::span<const double> s, const KimKautz08Params& p) { return tmo::kimkautz08_mapper(s, p); });

const OperatorSpec vanhateren06 = typed_split<VanHateren06Params>(typed_operator<VanHateren06Params>({
    .name = "vanhateren06",
    .summary = "static model of human cones (van Hateren)",
    .description =
        "I = L A_pupil trolands; the outer-segment signal x solves 0.09 x^5 + x^4 = 1 / (2.8e-3 + 1.6e-4 "
        "I) and the response 1 - x / x(0) is the display value (the cone's compressive signal, shown "
        "as it is). Colour by ratio^s, s = 1/2.2 (the response is encoded). Input times --luminance-scale is luminance in cd/m^2.",
    .reference = "J. H. van Hateren, Encoding of High Dynamic Range Video with a Model of Human Cones, "
                 "ACM TOG 25(4) 2006",
    .output = OutputKind::display_encoded,
    .scope = Scope::global,
    .params = vanhateren06_params,
    .tunables = vanhateren06_tunables,
    .work_bytes_per_pixel = 18,  // measured peak 21 B/px in all; the global floor is 30
    .stats = luminance_stat_specs,
}, [](Image img, const VanHateren06Params& p) { return tmo::vanhateren06(std::move(img), p); }),
    [](const VanHateren06Params&, int, int) { return tmo::vanhateren06_gatherer(); },
    [](std::span<const double> s, const VanHateren06Params& p) { return tmo::vanhateren06_mapper(s, p); });

const OperatorSpec ferwerda96 = typed_split<Ferwerda96Params>(typed_operator<Ferwerda96Params>({
    .name = "ferwerda96",
    .summary = "threshold-versus-intensity matching of scene and display, cones and rods",
    .description =
        "C_d = (m_C C + v m_R k L) / L_dmax with m_C, m_R the ratios of the photopic and scotopic "
        "threshold luminances at the display and the world adaptation, k = max(0, (100 - L_wa / 4) / "
        "(100 + L_wa)) the rods' share and v = (1.05, 0.97, 1.27) their tint; clamped to [0, 1]. Input "
        "times --luminance-scale in cd/m^2.",
    .reference = "J. A. Ferwerda, S. N. Pattanaik, P. Shirley, D. P. Greenberg, A Model of Visual "
                 "Adaptation for Realistic Image Synthesis, Proc. SIGGRAPH 96",
    .output = OutputKind::display_linear,
    .scope = Scope::global,
    .params = ferwerda96_params,
    .tunables = ferwerda96_tunables,
    .work_bytes_per_pixel = 18,  // measured peak 21 B/px in all; the global floor is 30
    .stats = luminance_stat_specs,
}, [](Image img, const Ferwerda96Params& p) { return tmo::ferwerda96(std::move(img), p); }),
    [](const Ferwerda96Params& p, int, int) { return tmo::ferwerda96_gatherer(p); },
    [](std::span<const double> s, const Ferwerda96Params& p) { return tmo::ferwerda96_mapper(s, p); });

const OperatorSpec pattanaik00 = typed_temporal<Pattanaik00Params, tmo::Pattanaik00State>(typed_split<Pattanaik00Params>(typed_operator<Pattanaik00Params>({
    .name = "pattanaik00",
    .summary = "visual adaptation model of cones and rods (static), global or local",
    .description =
        "Cone and rod responses B L^n / (L^n + sigma(A)^n), n = 0.73, adapted to A (5 x the log-average "
        "unless given; --local: per pixel, the edge-preserving mean of its 9x9 disc); the scene's "
        "response range (white 5 A, dark A / 6.4) is mapped into the display's (adapted to 25 cd/m^2) "
        "and inverted through the display's cone response; rods add achromatic light, the cone "
        "response's slope sets the saturation. Input times --luminance-scale is luminance in cd/m^2.",
    .reference = "S. N. Pattanaik, J. Tumblin, H. Yee, D. P. Greenberg, Time-Dependent Visual Adaptation "
                 "for Fast Realistic Image Display, Proc. SIGGRAPH 2000; S. N. Pattanaik, H. Yee, Adaptive "
                 "Gain Control for High Dynamic Range Image Display, SCCG 2002",
    .output = OutputKind::display_linear,
    .scope = Scope::global,
    .local_switch = "local",
    .params = pattanaik00_params,
    .tunables = pattanaik00_tunables,
    .work_bytes_per_pixel = 26,  // --local: luminance and log5 planes, measured peak 26 B/px in all
    .stats = luminance_stat_specs,
}, [](Image img, const Pattanaik00Params& p) { return tmo::pattanaik00(std::move(img), p); }),
    [](const Pattanaik00Params& p, int, int) { return tmo::pattanaik00_gatherer(p); },
    [](std::span<const double> s, const Pattanaik00Params& p) { return tmo::pattanaik00_mapper(s, p); }),
    [](Image img, const Pattanaik00Params& p, std::optional<tmo::Pattanaik00State>& state, double seconds) {
        return tmo::pattanaik00_frame(std::move(img), p, state, seconds);
    });

}  // namespace hdrtone::specs
