// SPDX-License-Identifier: MIT
#include "io/encode.hpp"

#include <algorithm>
#include <vector>

#include "hdrtone/parallel.hpp"

namespace hdrtone::io {

std::uint64_t count_out_of_unit_range(const Image& image) {
    const int w = image.width(), h = image.height();
    std::vector<std::uint64_t> partial(row_chunk_count(h, w), 0);
    parallel_for_rows(h, w, [&](const RowChunk& c) {
        std::uint64_t n = 0;
        for (int y = c.y0; y < c.y1; ++y)
            for (float v : image.row(y)) n += !(v >= 0.0f && v <= 1.0f);
        partial[c.index] = n;
    });
    std::uint64_t total = 0;
    for (auto n : partial) total += n;
    return total;
}

WriteReport ldr_report(const Image& image, std::string_view format) {
    WriteReport report;
    report.clipped = count_out_of_unit_range(image);
    if (report.clipped > 0) {
        report.warnings.push_back(std::to_string(report.clipped) + " of " +
                                  std::to_string(image.value_count()) +
                                  " values were outside [0, 1] and were clipped for the LDR " +
                                  std::string(format) + " output");
    }
    return report;
}

void write_rows(const Image& image, ByteSink& out,
                const std::function<void(int, int, std::string&)>& format_rows) {
    const int w = image.width(), h = image.height();
    const int chunks = row_chunk_count(h, w);
    const int batch = 4 * thread_limit();
    std::vector<std::string> text(batch);
    for (int first = 0; first < chunks; first += batch) {
        const int n = std::min(batch, chunks - first);
        const int y_begin = row_chunk(first, h, w).y0;
        const int y_end = row_chunk(first + n - 1, h, w).y1;
        // Chunks of the batch, as a sub-image of rows [y_begin, y_end).
        parallel_for_rows(y_end - y_begin, w, [&](const RowChunk& c) {
            std::string& t = text[c.index % batch];
            t.clear();
            format_rows(y_begin + c.y0, y_begin + c.y1, t);
        });
        const int sub_chunks = row_chunk_count(y_end - y_begin, w);
        for (int i = 0; i < sub_chunks; ++i) {
            const std::string& t = text[i % batch];
            out.write({reinterpret_cast<const unsigned char*>(t.data()), t.size()});
        }
    }
}

}  // namespace hdrtone::io
