// SPDX-License-Identifier: MIT
#pragma once

#include <string_view>

namespace hdrtone {

std::string_view version();

}  // namespace hdrtone
