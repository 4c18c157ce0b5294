// SPDX-License-Identifier: MIT
// Binary netpbm rasters: P4, P5, P6 (8 or 16 bits per sample).

#include <array>
#include <atomic>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hdrtone/parallel.hpp"
#include "io/decimal.hpp"
#include "io/formats.hpp"
#include "io/input.hpp"
#include "io/netpbm.hpp"

namespace hdrtone::io::netpbm {

namespace {

std::uint64_t binary_row_bytes(const Header& h) {
    const int samples_per_pixel = h.kind == '6' ? 3 : 1;
    const std::uint64_t bytes_per_sample = h.maxval > 255 ? 2 : 1;
    return h.kind == '4' ? (h.width + 7) / 8 : h.width * samples_per_pixel * bytes_per_sample;
}

// Called before the image is allocated, so a small file claiming a huge raster costs nothing.
}  // namespace

void check_binary_raster(const Input& in, const Header& h) {
    const std::uint64_t needed = binary_row_bytes(h) * h.height;
    const std::uint64_t have = in.size() - std::min<std::size_t>(h.raster, in.size());
    if (have < needed) {
        in.fail_binary(in.size(), "truncated raster: expected " + std::to_string(needed) +
                                      " bytes, found " + std::to_string(have));
    }
}

void read_binary(const Input& in, const Header& h, Image& img, double scale, int first_row) {
    const bool bitmap = h.kind == '4';
    const int samples_per_pixel = h.kind == '6' ? 3 : 1;
    const std::uint64_t bytes_per_sample = h.maxval > 255 ? 2 : 1;
    const std::uint64_t row_bytes = binary_row_bytes(h);
    const unsigned char* base = in.data() + h.raster;
    const int w = img.width();
    parallel_for_rows(img.height(), w, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const unsigned char* src = base + row_bytes * y;
            float* out = img.row(y).data();
            for (int x = 0; x < w; ++x) {
                if (bitmap) {
                    float v = (src[x >> 3] >> (7 - (x & 7)) & 1) ? 0.0f : 1.0f;
                    out[3 * x] = out[3 * x + 1] = out[3 * x + 2] = v;
                    continue;
                }
                for (int k = 0; k < samples_per_pixel; ++k) {
                    std::uint64_t i = static_cast<std::uint64_t>(x) * samples_per_pixel + k;
                    unsigned s = bytes_per_sample == 2 ? (src[2 * i] << 8 | src[2 * i + 1]) : src[i];
                    if (s > h.maxval) {
                        in.fail_binary(h.raster + row_bytes * y + i * bytes_per_sample,
                                       "sample " + std::to_string(s) + " for pixel (" +
                                           std::to_string(x) + ", " + std::to_string(first_row + y) +
                                           ") is above the colour resolution " +
                                           std::to_string(h.maxval));
                    }
                    float v = static_cast<float>(s * scale);
                    if (samples_per_pixel == 3) {
                        out[3 * x + k] = v;
                    } else {
                        out[3 * x] = out[3 * x + 1] = out[3 * x + 2] = v;
                    }
                }
            }
        }
    });
}

}  // namespace hdrtone::io::netpbm
