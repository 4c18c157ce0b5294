// SPDX-License-Identifier: MIT
#include "hdrtone/image.hpp"

#include <stdexcept>
#include <string>

namespace hdrtone {

Image::Image(int width, int height) : width_(width), height_(height) {
    if (width < 0 || height < 0) {
        throw std::invalid_argument("image size must not be negative: " + std::to_string(width) +
                                    "x" + std::to_string(height));
    }
    data_.assign(3 * pixel_count(), 0.0f);
}

}  // namespace hdrtone
