// SPDX-License-Identifier: MIT
#include "hdrtone/version.hpp"

namespace hdrtone {

std::string_view version() { return HDRTONE_VERSION; }

}  // namespace hdrtone
