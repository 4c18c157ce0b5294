// SPDX-License-Identifier: MIT
#pragma once
// Internal: a float plane (one value per pixel, row-major) whose values start indeterminate, for
// code that writes every value before reading it: resizing it skips the zero fill, which on a
// fresh plane is a whole extra pass over memory.

#include <vector>

#include "hdrtone/image.hpp"

namespace hdrtone {

using Plane = std::vector<float, detail::DefaultInitAllocator<float>>;

}  // namespace hdrtone
