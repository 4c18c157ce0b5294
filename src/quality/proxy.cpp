// SPDX-License-Identifier: MIT
// reduce_for_proxy: the small stand-in image `--auto` scores its candidates on.

#include <algorithm>
#include <stdexcept>

#include "hdrtone/auto_tune.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone {

namespace {

std::uint64_t reduced_pixels(int width, int height, std::uint64_t k) {
    return ((static_cast<std::uint64_t>(width) + k - 1) / k) *
           ((static_cast<std::uint64_t>(height) + k - 1) / k);
}

}  // namespace

Image reduce_for_proxy(const Image& image, std::uint64_t max_pixels) {
    if (max_pixels == 0)
        throw std::invalid_argument("reduce_for_proxy: max_pixels must be at least 1");
    std::uint64_t k = 1;
    while (reduced_pixels(image.width(), image.height(), k) > max_pixels) ++k;
    if (k == 1) return image;
    const int factor = static_cast<int>(k);
    const int width = (image.width() + factor - 1) / factor,
              height = (image.height() + factor - 1) / factor;
    Image out(width, height, Image::Uninitialized{});
    parallel_for_rows(height, width, [&](const RowChunk& chunk) {
        std::vector<double> sums(3 * static_cast<std::size_t>(width));
        for (int y = chunk.y0; y < chunk.y1; ++y) {
            std::fill(sums.begin(), sums.end(), 0.0);
            const int y0 = y * factor, y1 = std::min(image.height(), y0 + factor);
            for (int row = y0; row < y1; ++row) {
                const auto in = image.row(row);
                for (int x = 0; x < image.width(); ++x)
                    for (int c = 0; c < 3; ++c)
                        sums[3 * static_cast<std::size_t>(x / factor) + c] += in[3 * x + c];
            }
            const auto o = out.row(y);
            for (int x = 0; x < width; ++x) {
                const int x0 = x * factor, x1 = std::min(image.width(), x0 + factor);
                const double count = static_cast<double>(y1 - y0) * (x1 - x0);
                for (int c = 0; c < 3; ++c)
                    o[3 * x + c] =
                        static_cast<float>(sums[3 * static_cast<std::size_t>(x) + c] / count);
            }
        }
    });
    return out;
}

}  // namespace hdrtone
