// SPDX-License-Identifier: MIT
#pragma once
// Internal helpers shared by the format writers: counting values, LDR quantisation, and
// formatting rows in parallel while writing them in order.

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hdrtone/image.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone::io {

// Display value -> code value: round(clamp(v, 0, 1) * max_code); NaN -> 0.
inline unsigned quantise(float v, unsigned max_code) {
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return max_code;
    // lround of the positive product as truncation of the sum in double: exact (no product
    // reaches 2^52), and inline where lround is a call per value.
    return static_cast<unsigned>(static_cast<double>(v * static_cast<float>(max_code)) + 0.5);
}

// How many values of the image `pred` holds for, counted in parallel: one partial per row
// chunk, summed in order.
template <typename Pred>
std::uint64_t count_values(const Image& image, Pred pred) {
    const int w = image.width(), h = image.height();
    return parallel_reduce_rows(h, w, std::uint64_t{0}, [&](const RowChunk& c) {
        std::uint64_t n = 0;
        for (int y = c.y0; y < c.y1; ++y)
            for (float v : image.row(y)) n += pred(v);
        return n;
    }, [](std::uint64_t a, std::uint64_t b) { return a + b; });
}

// How many values an LDR writer clamps: below 0, above 1, or not finite.
std::uint64_t count_out_of_unit_range(const Image& image);
// The report of an LDR write: the count and one warning when it is not zero.
WriteReport ldr_report(const Image& image, std::string_view format);
// The same from a count of clipped values among `values` (for writers that see rows in bands).
WriteReport ldr_report(std::uint64_t clipped, std::uint64_t values, std::string_view format);

// The bytes of a chunk of rows being written. Unlike std::string, growing it leaves the new
// bytes uninitialised: a writer can make room for the worst case, fill what it needs and shrink
// back, and the pages it did not reach are never touched (fresh memory costs a page fault per
// 4 KiB) nor zero-filled.
using ChunkText = std::vector<char, detail::DefaultInitAllocator<char>>;

// Formats rows [y0, y1) into `text` (called in parallel on disjoint row ranges), and writes
// the results to `out` in row order, holding at most a few chunks per thread in memory.
void write_rows(const Image& image, ByteSink& out,
                const std::function<void(int y0, int y1, ChunkText& text)>& format_rows);

}  // namespace hdrtone::io
