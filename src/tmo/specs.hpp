// SPDX-License-Identifier: MIT
#pragma once
// The registry entries of every operator of operators.def, each defined next to its operator.

#include "hdrtone/registry.hpp"

namespace hdrtone::specs {

#define HDRTONE_OPERATOR(id, name) extern const OperatorSpec id;
#include "tmo/operators.def"
#undef HDRTONE_OPERATOR

}  // namespace hdrtone::specs
