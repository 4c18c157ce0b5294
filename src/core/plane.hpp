// SPDX-License-Identifier: MIT
#pragma once
// Internal: a float plane (one value per pixel, row-major) whose values start indeterminate, for
// code that writes every value before reading it: resizing it skips the zero fill, which on a
// fresh plane is a whole extra pass over memory.

#include <span>
#include <vector>

#include "hdrtone/image.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone {

using Plane = std::vector<float, detail::DefaultInitAllocator<float>>;

// The mean of a width x height plane, summed in double per row chunk, chunks in order (the
// same at every thread count).
inline double plane_mean(std::span<const float> p, int width, int height) {
    if (p.empty()) return 0;
    const double sum = parallel_reduce_rows(height, width, 0.0, [&](const RowChunk& c) {
        double s = 0;
        const std::size_t end = static_cast<std::size_t>(c.y1) * width;
        for (std::size_t i = static_cast<std::size_t>(c.y0) * width; i < end; ++i) s += p[i];
        return s;
    }, [](double a, double b) { return a + b; });
    return sum / static_cast<double>(p.size());
}

}  // namespace hdrtone
