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

constexpr ParamSpec with_default(ParamSpec spec, double value) {
    spec.default_value = value;
    return spec;
}

constexpr tmo::Fattal02Params f02{};
constexpr std::array<ParamSpec, 10> fattal02_params{{
    {.name = "alpha",
     .help = "gradient threshold as a multiple of each pyramid level's mean gradient",
     .default_value = f02.alpha,
     .min = 0,
     .max = 100,
     .min_exclusive = true},
    {.name = "beta",
     .help = "attenuation exponent: gradients above the threshold scale by (g / t)^(beta - 1)",
     .default_value = f02.beta,
     .min = 0,
     .max = 1,
     .min_exclusive = true},
    {.name = "gamma",
     .help = "power on the integrated luminance (global contrast)",
     .default_value = f02.gamma,
     .min = 0,
     .max = 10,
     .min_exclusive = true},
    {.name = "noise",
     .help = "gradient noise floor added before attenuating (ln units per pixel)",
     .default_value = f02.noise,
     .min = 0,
     .max = 10},
    {.name = "detail-level",
     .type = ParamType::integer,
     .help = "finest attenuated pyramid level (at --reference-size): finer detail is kept as it is",
     .default_value = double(f02.detail_level),
     .min = 0,
     .max = 16},
    {.name = "white-point",
     .help = "percent of pixels that end at or above 1",
     .unit = "%",
     .default_value = f02.white_point,
     .min = 0,
     .max = 50},
    {.name = "black-point",
     .help = "percent of pixels that end at or below 0",
     .unit = "%",
     .default_value = f02.black_point,
     .min = 0,
     .max = 50},
    {.name = "reference-size",
     .type = ParamType::integer,
     .help = "smaller image side the detail level and noise refer to (the result then does not "
             "depend on the image size); 0: pfstmo's rule, levels counted on the image itself",
     .unit = "pixels",
     .default_value = double(f02.reference_size),
     .min = 0,
     .max = 1 << 20},
    with_default(saturation_param, f02.color.saturation),
    color_param,
}};

constexpr tmo::Ferradans11Params fe11{};
constexpr std::array<ParamSpec, 3> ferradans11_params{{
    {.name = "rho",
     .help = "adaptation shift rho: larger is darker (log10 units of the adaptation level)",
     .default_value = fe11.rho,
     .min = -10,
     .max = 10},
    {.name = "inv-alpha",
     .help = "kernel width: standard deviation = smaller side / inv-alpha; larger gives more local "
             "contrast",
     .default_value = fe11.inv_alpha,
     .min = 0.1,
     .max = 100},
    {.name = "max-iterations",
     .type = ParamType::integer,
     .help = "cap on the contrast-enhancement iterations (they stop earlier once converged)",
     .default_value = double(fe11.max_iterations),
     .min = 0,
     .max = 10000},
}};

}  // namespace

const OperatorSpec ferradans11{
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
    .params = ferradans11_params,
    .apply =
        [](Image img, const ParamValues& v) {
            return tmo::ferradans11(
                std::move(img), {.rho = real(v, "rho"),
                                 .inv_alpha = real(v, "inv-alpha"),
                                 .max_iterations = static_cast<int>(v.number("max-iterations"))});
        },
    // u0 and u per channel (24 B/px) and a median copy. Peak RSS of whole runs, one thread:
    // 42 B/px at 0.7 Mpx (mpi_atrium_3), 35.7 B/px at 8.4 Mpx; 12 + 36 covers both.
    .work_bytes_per_pixel = 36,
};

const OperatorSpec fattal02{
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
    .params = fattal02_params,
    .apply =
        [](Image img, const ParamValues& v) {
            return tmo::fattal02(std::move(img),
                                 {.alpha = real(v, "alpha"),
                                  .beta = real(v, "beta"),
                                  .gamma = real(v, "gamma"),
                                  .noise = real(v, "noise"),
                                  .detail_level = static_cast<int>(v.number("detail-level")),
                                  .white_point = real(v, "white-point"),
                                  .black_point = real(v, "black-point"),
                                  .reference_size = static_cast<int>(v.number("reference-size")),
                                  .color = color_params(v)});
        },
    // Luminance, attenuation and divergence planes plus pyramid temporaries. Peak RSS of whole
    // runs, one thread: 30.1 B/px at 0.7 Mpx (mpi_atrium_3), 25.4 B/px at 8.4 Mpx.
    .work_bytes_per_pixel = 24,
};

}  // namespace hdrtone::specs
