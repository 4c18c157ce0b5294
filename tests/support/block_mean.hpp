// SPDX-License-Identifier: MIT
#pragma once
// The k x k block means of an image, summed in double: a reference downscale written
// independently of the library's (tests/tmo/*_test.cpp have their own copies to fold in here).

#include "hdrtone/image.hpp"

namespace hdrtone::test {

// `img` reduced by the integer factor k (its size divided by k, any leftover rows and columns
// dropped), each pixel the mean of its block.
inline Image block_mean(const Image& img, int k) {
    Image out(img.width() / k, img.height() / k);
    for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x)
            for (int c = 0; c < 3; ++c) {
                double sum = 0;
                for (int j = 0; j < k; ++j)
                    for (int i = 0; i < k; ++i) sum += img.at(k * x + i, k * y + j)[c];
                out.at(x, y)[c] = static_cast<float>(sum / (k * k));
            }
    return out;
}

}  // namespace hdrtone::test
