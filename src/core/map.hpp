// SPDX-License-Identifier: MIT
#pragma once
// Internal building blocks: apply a function to every value or pixel of an image, in parallel.

#include "hdrtone/image.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone {

// out = f(v) for every channel value.
template <typename F>
Image map_values(const Image& in, F f) {
    Image out(in.width(), in.height(), Image::Uninitialized{});
    parallel_for_rows(in.height(), in.width(), [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            auto src = in.row(y);
            auto dst = out.row(y);
            for (std::size_t i = 0; i < src.size(); ++i) dst[i] = f(src[i]);
        }
    });
    return out;
}

// f(const float* rgb_in, float* rgb_out) for every pixel.
template <typename F>
Image map_pixels(const Image& in, F f) {
    Image out(in.width(), in.height(), Image::Uninitialized{});
    const int w = in.width();
    parallel_for_rows(in.height(), w, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const float* src = in.row(y).data();
            float* dst = out.row(y).data();
            for (int x = 0; x < w; ++x) f(src + 3 * x, dst + 3 * x);
        }
    });
    return out;
}

// v = f(v) for every channel value, in place (no new image: fresh memory costs page faults).
template <typename F>
void map_values_in_place(Image& image, F f) {
    parallel_for_rows(image.height(), image.width(), [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y)
            for (float& v : image.row(y)) v = f(v);
    });
}

}  // namespace hdrtone
