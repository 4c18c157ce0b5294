// SPDX-License-Identifier: MIT
#pragma once
// Ferwerda, Pattanaik, Shirley, Greenberg, "A Model of Visual Adaptation for Realistic Image
// Synthesis", Proc. SIGGRAPH 96. operators.md section 2.12. Threshold-versus-intensity
// matching: a just-noticeable difference at the world adaptation luminance L_wa becomes one at
// the display adaptation L_da, for cones (photopic TVI t_p) and rods (scotopic TVI t_s):
//   C_d = (m_C C + v_C m_R k L) / L_dmax,  m_C = t_p(L_da) / t_p(L_wa),  m_R = t_s(L_da) / t_s(L_wa)
// k = max(0, (sigma - L_wa / 4) / (sigma + L_wa)), sigma = 100 cd/m^2, the rods' share (they
// saturate in daylight); v = (1.05, 0.97, 1.27) tints the rod signal (scotopic vision looks
// bluish); clamped to [0, 1]. Input in cd/m^2.
// Output: display-linear (a fraction of the display's maximum luminance).

#include <optional>

#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

struct Ferwerda96Params {
    float display_max = 100.0f;                 // L_dmax, cd/m^2
    std::optional<float> display_adaptation;    // L_da, cd/m^2; nullopt: L_dmax / 2
    std::optional<float> world_adaptation;      // L_wa, cd/m^2; nullopt: 5 x the log-average luminance
    // cd/m^2 per input unit. 179 is Radiance's luminous efficacy (lm/W): an RGBE file holds
    // radiance in W/(sr m^2), and 179 times it is luminance in cd/m^2. Use 1 for input in cd/m^2.
    float luminance_scale = 179.0f;
};

// log10 of the threshold luminance (cd/m^2) at adaptation luminance `l` (cd/m^2) for cones
// (photopic) and rods (scotopic): the paper's eqs. 1 and 2 (fits of Blackwell's and Aguilar
// and Stiles' data).
double ferwerda96_log_tvi_photopic(double l);
double ferwerda96_log_tvi_scotopic(double l);

// Takes the image by value: pass std::move(image) to tone-map it in place.
Image ferwerda96(Image image, const Ferwerda96Params& params = {});

}  // namespace hdrtone::tmo
