// SPDX-License-Identifier: MIT
#include "hdrtone/image.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace hdrtone {

Image::Image(int width, int height) : Image(width, height, Uninitialized{}) {
    std::fill(data_.begin(), data_.end(), 0.0f);
}

Image::Image(int width, int height, Uninitialized) : width_(width), height_(height) {
    if (width < 0 || height < 0) {
        throw std::invalid_argument("image size must not be negative: " + std::to_string(width) +
                                    "x" + std::to_string(height));
    }
    data_.resize(3 * pixel_count());
}

}  // namespace hdrtone
