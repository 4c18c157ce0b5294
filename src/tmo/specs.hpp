// SPDX-License-Identifier: MIT
#pragma once
// Registry entries, each defined next to its operator family; listed in registry.cpp.

#include "hdrtone/registry.hpp"

namespace hdrtone::specs {

extern const OperatorSpec clamp, equalize, equalize_clamp, gamma, clamp_gamma;  // basic_specs.cpp
extern const OperatorSpec mantiuk08;  // mantiuk08_specs.cpp

}  // namespace hdrtone::specs
