// SPDX-License-Identifier: MIT
#pragma once
// Internal building blocks: apply a function to every value or pixel of an image, in parallel.

#include "hdrtone/image.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone {

// f(k) for every index k of a width x height plane (row-major), in parallel by rows.
template <typename F>
void for_each_pixel(int width, int height, F f) {
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        const std::size_t end = static_cast<std::size_t>(c.y1) * width;
        for (std::size_t i = static_cast<std::size_t>(c.y0) * width; i < end; ++i) f(i);
    });
}

// v = f(v) for every channel value, in place (no new image: fresh memory costs page faults).
template <typename F>
void map_values_in_place(Image& image, F f) {
    parallel_for_rows(image.height(), image.width(), [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y)
            for (float& v : image.row(y)) v = f(v);
    });
}

// f(row) for every row of the image (a std::span<float> of 3 * width values), in parallel: for
// kernels that work on whole arrays (fast_math.hpp's in-place functions).
template <typename F>
void map_rows_in_place(Image& image, F f) {
    parallel_for_rows(image.height(), image.width(), [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) f(image.row(y));
    });
}

// The image with v = f(v) for every channel value. Takes the image by value: callers that
// pass std::move(image) get the work done in place, others a copy.
template <typename F>
Image map_values(Image image, F f) {
    map_values_in_place(image, f);
    return image;
}

// f(const float* rgb_in, float* rgb_out) for every pixel, in place: rgb_in and rgb_out are the
// same three floats, so f must read all of them before writing any.
template <typename F>
Image map_pixels(Image image, F f) {
    const int w = image.width();
    parallel_for_rows(image.height(), w, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            float* p = image.row(y).data();
            for (int x = 0; x < w; ++x) f(p + 3 * x, p + 3 * x);
        }
    });
    return image;
}

}  // namespace hdrtone
