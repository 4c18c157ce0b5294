// SPDX-License-Identifier: MIT
#pragma once
// Pattanaik, Tumblin, Yee, Greenberg, "Time-Dependent Visual Adaptation for Fast Realistic
// Image Display", Proc. SIGGRAPH 2000; local adaptation after Pattanaik, Yee, "Adaptive Gain
// Control for High Dynamic Range Image Display", SCCG 2002. operators.md section 2.9.
// Cones and rods respond as R(L) = B L^n / (L^n + sigma(A)^n), n = 0.73, with a half-saturation
// sigma and a bleaching factor B set by their adaptation luminance A; the scene's response,
// between the responses to its white (5 A) and dark (A / 6.4), is mapped into the display's
// (adapted to 25 cd/m^2) and inverted through the display's cone response; rods add
// achromatic light. Input in cd/m^2. Output: display-linear, [0, 1].
//
// The adaptation state is explicit (Pattanaik00State): the static operator computes it from the
// image; a sequence mode carries it from frame to frame with pattanaik00_step.

#include <optional>

#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

// What the eye is adapted to: the adaptation luminances (cd/m^2) and the bleaching factors
// (the fraction of unbleached pigment, in (0, 1]) of cones and rods.
struct Pattanaik00State {
    double cone = 1;         // A_cone
    double rod = 1;          // A_rod
    double cone_bleach = 1;  // B_cone
    double rod_bleach = 1;   // B_rod
};

struct Pattanaik00Params {
    std::optional<float> cone;  // A_cone, cd/m^2; nullopt: 5 x the log-average luminance
    std::optional<float> rod;   // A_rod, cd/m^2; nullopt: 5 x the log-average luminance
    bool local = false;         // adaptation per pixel from the edge-preserving local mean
    // cd/m^2 per input unit. 179 is Radiance's luminous efficacy (lm/W): an RGBE file holds
    // radiance in W/(sr m^2), and 179 times it is luminance in cd/m^2. Use 1 for input in cd/m^2.
    float luminance_scale = 179.0f;
};

inline constexpr double pattanaik00_n = 0.73;  // exponent of the Naka-Rushton responses

// Steady state at the given adaptation luminances: B_cone = 2e6 / (2e6 + A_cone),
// B_rod = 0.04 / (0.04 + A_rod).
Pattanaik00State pattanaik00_steady_state(double cone, double rod);
// The static operator's state for an image already in cd/m^2 (luminance_scale applied): its
// parameters' levels, else 5 x the log-average exp(mean ln(L + 1e-4)) - 1e-4.
Pattanaik00State pattanaik00_state(const Image& image, const Pattanaik00Params& params);
// One time step of dt seconds towards the goal luminances (paper, section 4: exponential
// adaptation with t0 = 80 ms / 150 ms, bleaching with tau = 110 s / 400 s); for sequences.
Pattanaik00State pattanaik00_step(const Pattanaik00State& state, double goal_cone, double goal_rod,
                                  double dt);

// One frame of a sequence (paper, section 4): the frame's own static state
// (pattanaik00_state) is the goal, and `state` moves towards it over dt seconds
// (pattanaik00_step) before the frame is mapped with it. An empty `state` (the first frame)
// starts adapted to the goal, so the first frame is the static result. Updates `state`.
Image pattanaik00_frame(Image image, const Pattanaik00Params& params,
                        std::optional<Pattanaik00State>& state, double dt);

// Half-saturation luminances of cones and rods adapted to `a` cd/m^2 (Hunt's model).
double pattanaik00_sigma_cone(double a);
double pattanaik00_sigma_rod(double a);

// Takes the image by value: pass std::move(image) to tone-map it in place.
Image pattanaik00(Image image, const Pattanaik00Params& params = {});
// With an explicit adaptation state in cd/m^2 (params.cone and params.rod are then not used; with
// params.local the state still sets the display mapping, each pixel its own adaptation).
Image pattanaik00(Image image, const Pattanaik00Params& params, const Pattanaik00State& state);

}  // namespace hdrtone::tmo
