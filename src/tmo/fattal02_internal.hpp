// SPDX-License-Identifier: MIT
#pragma once
// Internal steps of fattal02 (fattal02.cpp), for the tests.

#include <span>

#include "core/plane.hpp"
#include "hdrtone/tmo/fattal02.hpp"

namespace hdrtone::tmo {

// The attenuation map Phi (level 0, width x height) of a log-luminance plane H.
Plane fattal02_attenuation(std::span<const float> h, int width, int height,
                           const Fattal02Params& params);
// The right-hand side div(G) of the Poisson equation for H and Phi.
Plane fattal02_divergence(std::span<const float> h, std::span<const float> phi, int width,
                          int height);

}  // namespace hdrtone::tmo
