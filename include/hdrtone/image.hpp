// SPDX-License-Identifier: MIT
#pragma once
// The one image type of hdrtone: linear float RGB, interleaved, row-major, top row first.

#include <cstddef>
#include <span>
#include <vector>

namespace hdrtone {

class Image {
public:
    static constexpr int channels = 3;

    Image() = default;
    // A width x height image with every value 0. Throws std::invalid_argument for negative sizes.
    Image(int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return data_.empty(); }
    std::size_t pixel_count() const { return static_cast<std::size_t>(width_) * height_; }
    std::size_t value_count() const { return data_.size(); }

    // 3 * width floats: R, G, B of pixel 0, then pixel 1, ...
    std::span<float> row(int y) { return {data_.data() + row_offset(y), row_size()}; }
    std::span<const float> row(int y) const { return {data_.data() + row_offset(y), row_size()}; }
    // Every value of the image, rows one after another.
    std::span<float> values() { return data_; }
    std::span<const float> values() const { return data_; }
    // The three channels of pixel (x, y).
    std::span<float, 3> at(int x, int y) {
        return std::span<float, 3>(data_.data() + row_offset(y) + 3 * static_cast<std::size_t>(x), 3);
    }
    std::span<const float, 3> at(int x, int y) const {
        return std::span<const float, 3>(data_.data() + row_offset(y) + 3 * static_cast<std::size_t>(x),
                                         3);
    }

    friend bool operator==(const Image&, const Image&) = default;

private:
    std::size_t row_size() const { return 3 * static_cast<std::size_t>(width_); }
    std::size_t row_offset(int y) const { return static_cast<std::size_t>(y) * row_size(); }

    int width_ = 0;
    int height_ = 0;
    std::vector<float> data_;
};

}  // namespace hdrtone
