// SPDX-License-Identifier: MIT
#pragma once
// Lischinski, Farbman, Uyttendaele, Szeliski, "Interactive Local Adjustment of Tonal Values",
// ACM TOG 25(3) (SIGGRAPH 2006), section 5's automatic tone mapping (operators.md 2.15).
//
// Luminance L, l = log2 L. L_min and L_max are the 1st and 99th percentiles of the positive
// luminances, Lav the log-average (delta 1e-6). The key a is Reinhard's JGT 2002 estimate
// 0.18 * 4^((2 log2 Lav - log2 L_min - log2 L_max) / (log2 L_max - log2 L_min)) times
// key_scale, the white L_w = 1.5 * 2^(log2 L_max - log2 L_min - 5). Zones are f-stops:
// zone(p) = ceil(l_p - log2 L_min), clamped to [0, ceil(log2 L_max - log2 L_min)]. Each zone's
// representative R_z is the median luminance of its pixels; Reinhard's global curve with white
// gives its display value f_z = R'(1 + R' / L_w^2) / (1 + R'), R' = a R_z / Lav, and the
// exposure it wants is g_z = log2(f_z / R_z) stops.
// The exposure map e minimises the paper's eq. 1 with a constraint at every pixel:
//   sum_p w (e_p - g_p)^2 + lambda sum_{p~q} (e_p - e_q)^2 / (|l_p - l_q|^alpha + eps),
// 4-neighbours, w = 0.07, lambda = 0.4, alpha = 1, eps = 1e-4: the 5-point symmetric
// positive definite system (w I + lambda L_g) e = w g, solved by multigrid-preconditioned
// conjugate gradient (core/grid_pcg.hpp) from the constant e that best fits g until the
// relative residual ||w g - A e|| / ||w g|| is at most `tolerance`. Images above solve_pixels
// are solved on f x f blocks (the smallest f that fits): the Galerkin restriction of the same
// energy to exposure maps constant on each block (the best such map in the energy norm), then
// brought back to full resolution by joint bilateral upsampling guided by log2 L (Kopf et al.
// 2007), which keeps the exposure from bleeding across edges. Output: L_out = L 2^e, colour by
// ratio^saturation; display-linear.
// Targets: the paper's zones give g_p = g_zone(p), a step function of l. ZoneTargets::
// interpolated (the default) interpolates g_z linearly in l between the zones' log2 R_z
// (constant beyond the first and last), so that l + g(l), the target output, is a continuous
// increasing function of l; ZoneTargets::zones is the paper's step. (On the synthetic sun of
// the tests the steps leave no measurable ring either, at full resolution: the smoothness term
// absorbs them; the choice matters for smooth gradients that span several zones.)
// Differences from Luminance HDR on purpose: affinities on log2 luminance (the paper's; it
// uses linear L, which leaves edges in the dark almost unweighted); the solve at full
// resolution up to 2^18 pixels and on a grid of at most that many above, upsampled
// edge-aware (it solves on a grid 512 pixels wide whatever the image and upsamples the
// exposure bilinearly, which bleeds it across every edge by up to one coarse pixel: 8 pixels
// at 4096 wide). Its result shows concentric bands around the sun of kiara_1_dawn_1k.

#include "hdrtone/image.hpp"
#include "hdrtone/tmo/color_params.hpp"

namespace hdrtone::tmo {

enum class ZoneTargets { interpolated, zones };

struct Lischinski06Params {
    float key_scale = 1.0f;      // multiplies the automatic key (Luminance HDR's "alpha")
    float lambda = 0.4f;         // smoothness weight of eq. 1
    float data_weight = 0.07f;   // w of eq. 1, the same at every pixel
    float edge_exponent = 1.0f;  // alpha of the affinity, on log2 luminance
    float epsilon = 1e-4f;       // eps of the affinity
    ZoneTargets targets = ZoneTargets::interpolated;
    float tolerance = 1e-4f;        // relative residual of the full-resolution system
    int max_iterations = 500;       // cap on PCG iterations
    double solve_pixels = 1 << 18;  // largest grid solved; larger images are solved on blocks
    ColorParams color{};
};

Image lischinski06(Image image, const Lischinski06Params& params = {});

}  // namespace hdrtone::tmo
