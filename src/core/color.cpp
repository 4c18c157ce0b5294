// SPDX-License-Identifier: MIT
#include "hdrtone/color.hpp"

#include <vector>

#include "hdrtone/parallel.hpp"

namespace hdrtone {

double log_average_luminance(const Image& image, double delta) {
    if (image.pixel_count() == 0) return 0.0;
    const int w = image.width(), h = image.height();
    std::vector<double> partial(row_chunk_count(h, w), 0.0);
    parallel_for_rows(h, w, [&](const RowChunk& c) {
        double sum = 0.0;
        for (int y = c.y0; y < c.y1; ++y) {
            auto row = image.row(y);
            for (int x = 0; x < w; ++x) {
                double l = luminance(row[3 * x], row[3 * x + 1], row[3 * x + 2]);
                if (!(l >= 0.0) || !std::isfinite(l)) l = 0.0;
                sum += std::log(delta + l);
            }
        }
        partial[c.index] = sum;
    });
    double total = 0.0;
    for (double p : partial) total += p;
    return std::exp(total / static_cast<double>(image.pixel_count()));
}

}  // namespace hdrtone
