// SPDX-License-Identifier: MIT
#pragma once
// Internal helpers shared by the format writers: LDR quantisation and formatting rows in
// parallel while writing them in order.

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include "hdrtone/image.hpp"
#include "hdrtone/io.hpp"

namespace hdrtone::io {

// Display value -> code value: round(clamp(v, 0, 1) * max_code); NaN -> 0.
inline unsigned quantise(float v, unsigned max_code) {
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return max_code;
    return static_cast<unsigned>(std::lround(v * static_cast<float>(max_code)));
}

// How many values an LDR writer clamps: below 0, above 1, or not finite.
std::uint64_t count_out_of_unit_range(const Image& image);
// The report of an LDR write: the count and one warning when it is not zero.
WriteReport ldr_report(const Image& image, std::string_view format);

// Formats rows [y0, y1) into `text` (called in parallel on disjoint row ranges), and writes
// the results to `out` in row order, holding at most a few chunks per thread in memory.
void write_rows(const Image& image, ByteSink& out,
                const std::function<void(int y0, int y1, std::string& text)>& format_rows);

}  // namespace hdrtone::io
