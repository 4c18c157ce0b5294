// SPDX-License-Identifier: MIT
// Registry entries of two scene-adaptive local operators: Ashikhmin 2002 (local adaptation by
// the largest Gaussian within a contrast threshold, perceptual capacity curve) and Lischinski
// et al. 2006 (zone targets spread by an edge-aware least-squares solve). Defaults come from
// the parameter structs.

#include <array>
#include <string_view>
#include <utility>

#include "hdrtone/tmo/ashikhmin02.hpp"
#include "hdrtone/tmo/lischinski06.hpp"
#include "tmo/spec_helpers.hpp"
#include "tmo/specs.hpp"

namespace hdrtone::specs {

namespace {

using tmo::Ashikhmin02Params, tmo::Lischinski06Params;

constexpr std::array<std::string_view, 2> ashikhmin_detail_names{"ratio", "capacity"};
constexpr std::array<std::string_view, 2> zone_target_names{"interpolated", "zones"};

constexpr std::array ashikhmin02_params{
    param<&Ashikhmin02Params::simple>(
        {.name = "simple", .help = "no local adaptation: the global capacity curve TM(L) alone"}),
    param<&Ashikhmin02Params::detail>(
        {.name = "detail",
         .help = "how detail comes back: ratio (eq. 2, L TM(La) / La) or capacity "
                 "(eq. 4, TM(La) + TVI(TM(La)) / TVI(La) (L - La): detail kept in threshold steps)",
         .choices = ashikhmin_detail_names}),
    param<&Ashikhmin02Params::threshold>(
        {.name = "threshold",
         .help = "local contrast threshold: the adaptation area grows while "
                 "|G_s - G_2s| / G_s stays below it",
         .min = 0,
         .max = 1,
         .min_exclusive = true}),
    param<&Ashikhmin02Params::max_scale>(
        {.name = "max-scale",
         .help = "largest adaptation scale s (Gaussian standard deviation)",
         .unit = "pixels",
         .min = 1,
         .max = 64}),
    luminance_scale_param<&Ashikhmin02Params::luminance_scale>(),
    saturation_param<&Ashikhmin02Params::color>(),
};

constexpr std::array lischinski06_params{
    param<&Lischinski06Params::key_scale>(
        {.name = "key-scale",
         .help = "multiplier on the automatic key (Luminance HDR's alpha)",
         .min = 0,
         .max = 10,
         .min_exclusive = true}),
    param<&Lischinski06Params::lambda>({.name = "lambda",
                                        .help = "smoothness weight of the exposure map (eq. 1)",
                                        .min = 0,
                                        .max = 100,
                                        .min_exclusive = true}),
    param<&Lischinski06Params::data_weight>(
        {.name = "data-weight",
         .help = "weight w of every pixel's zone target (eq. 1)",
         .min = 0,
         .max = 100,
         .min_exclusive = true}),
    param<&Lischinski06Params::edge_exponent>(
        {.name = "edge-exponent",
         .help = "alpha of the affinity 1 / (|l_p - l_q|^alpha + eps), "
                 "l = log2 luminance",
         .min = 0.1,
         .max = 4}),
    param<&Lischinski06Params::epsilon>({.name = "epsilon",
                                         .help = "eps of the affinity",
                                         .min = 0,
                                         .max = 1,
                                         .min_exclusive = true}),
    param<&Lischinski06Params::targets>(
        {.name = "targets",
         .help = "exposure targets: interpolated between the zones' medians "
                 "(smooth gradients stay smooth) or the paper's step per zone",
         .choices = zone_target_names}),
    param<&Lischinski06Params::tolerance>(
        {.name = "tolerance",
         .help = "relative residual ||b - A e|| / ||b|| the solve stops at",
         .min = 0,
         .max = 1,
         .min_exclusive = true}),
    param<&Lischinski06Params::max_iterations>({.name = "max-iterations",
                                                .help = "cap on the conjugate-gradient iterations",
                                                .min = 1,
                                                .max = 100000}),
    param<&Lischinski06Params::solve_pixels>(
        {.name = "solve-pixels",
         .help = "largest grid the exposure is solved on; larger images "
                 "are solved on blocks and upsampled edge-aware",
         .unit = "pixels",
         .min = 1024,
         .max = 1e9}),
    saturation_param<&Lischinski06Params::color>(),
};

constexpr std::array ashikhmin02_tunables{TunableParam{"threshold", 0.2, 0.9, false}};
constexpr std::array lischinski06_tunables{TunableParam{"key-scale", 0.25, 4, true}};

}  // namespace

const OperatorSpec ashikhmin02 = typed_operator<Ashikhmin02Params>(
    {
        .name = "ashikhmin02",
        .summary = "local adaptation within a contrast threshold and a perceptual capacity curve "
                   "(Ashikhmin)",
        .description =
            "The adaptation luminance of a pixel is the largest Gaussian average G_s (s = 1 .. "
            "--max-scale pixels) whose local contrast |G_s - G_2s| / G_s stays below --threshold "
            "at "
            "every smaller scale; it is mapped by the integrated threshold-versus-intensity curve "
            "TM (capacity C(L) normalised between the smallest and largest luminance, display "
            "maximum 500 cd/m^2), and detail comes back as L TM(La) / La (eq. 2) or by capacity "
            "(eq. 4); --simple maps L by TM alone. Colour by ratio^saturation.",
        .reference = "M. Ashikhmin, A Tone Mapping Algorithm for High Contrast Images, Proc. 13th "
                     "Eurographics Workshop on Rendering, 2002",
        .output = OutputKind::display_linear,
        .scope = Scope::local,
        .params = ashikhmin02_params,
        .tunables = ashikhmin02_tunables,
        // Luminance, adaptation and three blurred planes plus the blur's scratch: 24 B/px.
        .work_bytes_per_pixel = 28,
    },
    [](Image img, const Ashikhmin02Params& p) { return tmo::ashikhmin02(std::move(img), p); });

const OperatorSpec lischinski06 = typed_operator<Lischinski06Params>(
    {
        .name = "lischinski06",
        .summary = "zone-based local exposure, spread by edge-aware least squares (Lischinski)",
        .description =
            "Zones of one f-stop between the 1st and 99th percentiles; each zone's median gets the "
            "exposure Reinhard's global curve (automatic key and white) would give it; the "
            "exposure "
            "map minimises w (e - g)^2 + lambda (grad e)^2 / (|grad log2 L|^alpha + eps), a sparse "
            "symmetric system solved by multigrid-preconditioned conjugate gradient to --tolerance "
            "(relative residual), at full resolution up to --solve-pixels, else on blocks whose "
            "exposure is upsampled edge-aware (joint bilateral on log2 L). L_out = L 2^e, colour "
            "by "
            "ratio^saturation.",
        .reference = "D. Lischinski, Z. Farbman, M. Uyttendaele, R. Szeliski, Interactive Local "
                     "Adjustment of Tonal Values, ACM TOG 25(3) 2006",
        .output = OutputKind::display_linear,
        .scope = Scope::local,
        .params = lischinski06_params,
        .tunables = lischinski06_tunables,
        // Luminance and exposure planes (8 B/px) and the solve grid: couplings, data, b, the mean
        // log luminance and the solver's double planes, about 60 B per grid pixel, at most
        // --solve-pixels of them (a quarter of the image at 0.7 Mpx: 15 B/px). Peak RSS of whole
        // runs: 41 B/px at 0.7 Mpx (mpi_atrium_3), 21.5 B/px at 8.4 Mpx, the image included.
        .work_bytes_per_pixel = 36,
    },
    [](Image img, const Lischinski06Params& p) { return tmo::lischinski06(std::move(img), p); });

}  // namespace hdrtone::specs
