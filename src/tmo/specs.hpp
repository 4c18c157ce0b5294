// SPDX-License-Identifier: MIT
#pragma once
// Registry entries, each defined next to its operator family; listed in registry.cpp.

#include "hdrtone/registry.hpp"

namespace hdrtone::specs {

extern const OperatorSpec clamp, equalize, equalize_clamp, gamma, clamp_gamma;  // basic_specs.cpp
extern const OperatorSpec reinhard02, drago03, reinhard05;  // photographic_specs.cpp
extern const OperatorSpec aces, aces_hill, hable, agx, pbr_neutral, lottes, reinhard_extended;  // display_specs.cpp
extern const OperatorSpec mantiuk08;  // mantiuk08_specs.cpp
extern const OperatorSpec fattal02, ferradans11;  // fourier_specs.cpp

}  // namespace hdrtone::specs
