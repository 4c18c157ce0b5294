// SPDX-License-Identifier: MIT
// Registry entries of the operators built on the FFT/DCT: Fattal 2002 (gradient domain, Poisson
// solve by DCT) and Ferradans 2011 (adaptation + variational contrast, DCT convolutions).
// Defaults come from the parameter structs.

#include <array>
#include <utility>

#include "hdrtone/tmo/fattal02.hpp"
#include "hdrtone/tmo/ferradans11.hpp"
#include "tmo/spec_helpers.hpp"
#include "tmo/specs.hpp"

namespace hdrtone::specs {

namespace {

using tmo::Fattal02Params, tmo::Ferradans11Params;

constexpr std::array fattal02_params{
    param<&Fattal02Params::alpha>({.name = "alpha",
                                   .help = "gradient threshold as a multiple of each pyramid level's mean gradient",
                                   .min = 0, .max = 100, .min_exclusive = true}),
    param<&Fattal02Params::beta>({.name = "beta",
                                  .help = "attenuation exponent: gradients above the threshold scale by (g / t)^(beta - 1)",
                                  .min = 0, .max = 1, .min_exclusive = true}),
    param<&Fattal02Params::gamma>({.name = "gamma", .help = "power on the integrated luminance (global contrast)",
                                   .min = 0, .max = 10, .min_exclusive = true}),
    param<&Fattal02Params::noise>({.name = "noise",
                                   .help = "gradient noise floor added before attenuating (ln units per pixel)",
                                   .min = 0, .max = 10}),
    param<&Fattal02Params::detail_level>({.name = "detail-level",
                                          .help = "finest attenuated pyramid level (at --reference-size): finer "
                                                  "detail is kept as it is",
                                          .min = 0, .max = 16}),
    param<&Fattal02Params::white_point>({.name = "white-point", .help = "percent of pixels that end at or above 1",
                                         .unit = "%", .min = 0, .max = 50}),
    param<&Fattal02Params::black_point>({.name = "black-point", .help = "percent of pixels that end at or below 0",
                                         .unit = "%", .min = 0, .max = 50}),
    param<&Fattal02Params::reference_size>({.name = "reference-size",
                                            .help = "smaller image side the detail level and noise refer to (the "
                                                    "result then does not depend on the image size); 0: pfstmo's "
                                                    "rule, levels counted on the image itself",
                                            .unit = "pixels", .min = 0, .max = 1 << 20}),
    saturation_param<&Fattal02Params::color>(),
    color_param<&Fattal02Params::color>(),
};

constexpr std::array ferradans11_params{
    param<&Ferradans11Params::rho>({.name = "rho",
                                    .help = "adaptation shift rho: larger is darker (log10 units of the adaptation level)",
                                    .min = -10, .max = 10}),
    param<&Ferradans11Params::inv_alpha>({.name = "inv-alpha",
                                          .help = "kernel width: standard deviation = smaller side / inv-alpha; "
                                                  "larger gives more local contrast",
                                          .min = 0.1, .max = 100}),
    param<&Ferradans11Params::max_iterations>({.name = "max-iterations",
                                               .help = "cap on the contrast-enhancement iterations (they stop "
                                                       "earlier once converged)",
                                               .min = 0, .max = 10000}),
};

constexpr std::array fattal02_tunables{TunableParam{"beta", 0.75, 0.98, false}};
constexpr std::array ferradans11_tunables{TunableParam{"rho", -6, 2, false}};

}  // namespace

const OperatorSpec ferradans11 = typed_operator<Ferradans11Params>({
    .name = "ferradans11",
    .summary = "visual adaptation and variational contrast enhancement (Ferradans), per channel",
    .description =
        "Per channel: a Weber-Fechner / Naka-Rushton adaptation curve around mu = sqrt(mean "
        "median) "
        "shifted by rho, then gradient descent on an ACE-like energy whose contrast term is a "
        "Gaussian "
        "(sigma = smaller side / inv-alpha) sum of a sigmoid of differences, evaluated with 7 DCT "
        "convolutions per iteration (mirrored borders); stops when the mean change is below 0.01.",
    .reference =
        "S. Ferradans, M. Bertalmio, E. Provenzi, V. Caselles, An Analysis of Visual "
        "Adaptation and Contrast Perception for Tone Mapping, IEEE TPAMI 33(10) 2011",
    .output = OutputKind::display_linear,
    .scope = Scope::local,
    .params = ferradans11_params,
    .tunables = ferradans11_tunables,
    // u0 and u per channel (24 B/px) and a median copy. Peak RSS of whole runs, one thread:
    // 42 B/px at 0.7 Mpx (mpi_atrium_3), 35.7 B/px at 8.4 Mpx; 12 + 36 covers both.
    .work_bytes_per_pixel = 36,
}, [](Image img, const Ferradans11Params& p) { return tmo::ferradans11(std::move(img), p); });

const OperatorSpec fattal02 = typed_operator<Fattal02Params>({
    .name = "fattal02",
    .summary = "gradient-domain compression (Fattal), exact Neumann Poisson solve by DCT",
    .description =
        "The gradients of ln L are attenuated by phi = ((|grad| + noise) / (alpha mean))^(beta - "
        "1) "
        "over a Gaussian pyramid (levels from --detail-level up), and the field is integrated "
        "exactly by a DCT Poisson solve with Neumann borders; exp(gamma U) is normalised between "
        "the --black-point and --white-point percentiles. Colour by ratio^saturation.",
    .reference =
        "R. Fattal, D. Lischinski, M. Werman, Gradient Domain High Dynamic Range "
        "Compression, ACM TOG 21(3) 2002",
    .output = OutputKind::display_linear,
    .scope = Scope::local,
    .params = fattal02_params,
    .tunables = fattal02_tunables,
    // Luminance, attenuation and divergence planes plus pyramid temporaries. Peak RSS of whole
    // runs, one thread: 30.1 B/px at 0.7 Mpx (mpi_atrium_3), 25.4 B/px at 8.4 Mpx.
    .work_bytes_per_pixel = 28,  // at least the local floor of tests/tmo/invalid_values_test.cpp
}, [](Image img, const Fattal02Params& p) { return tmo::fattal02(std::move(img), p); });

}  // namespace hdrtone::specs
