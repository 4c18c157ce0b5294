// SPDX-License-Identifier: MIT
#pragma once
// TMQI, the Tone-Mapped image Quality Index of H. Yeganeh and Z. Wang, "Objective Quality
// Assessment of Tone-Mapped Images", IEEE TIP 22(2), 657-667, 2013: how well an 8-bit tone-mapped
// image keeps the local structure of its HDR source (S, eqs. 1-6, five scales) and how natural its
// brightness and contrast statistics look (N, eqs. 7-9), combined as
// Q = 0.8012 S^0.3046 + 0.1988 N^0.7088 (eq. 10). Q, S, N are in [0, 1], higher is better.
//
// Definition used (written from the paper):
//  - HDR luminance Y = 0.2126 R + 0.7152 G + 0.0722 B of the linear values, rescaled as
//    Y <- round((2^32 - 1) / (max - min)) * (Y - min) (a constant HDR image gives Y = 0; so does
//    a luminance range above 2 (2^32 - 1), where the rounded factor is 0: scale such images down).
//    LDR luminance: the same weights applied to the 8-bit code values 0..255 (no linearisation).
//  - S_f, f = 16, 8, 4, 2, 1 cycles/degree: the mean over the "valid" region (no padding) of the
//    local map s of eq. 5 with an 11x11 Gaussian window (sigma 1.5); between scales both images
//    are 2x2-averaged (an odd last row/column averaged with itself) and decimated by 2.
//    S = prod S_f^w, w = (0.0448, 0.2856, 0.3001, 0.2363, 0.1333). A scale whose image is
//    smaller than 11x11 (the input is below 161 pixels in a dimension) has no valid region: it is
//    left out and the weights of the remaining scales are renormalised to sum 1. A negative S_f
//    (anti-correlated structure) counts as 0 in the product.
//  - N from the LDR luminance: mean m, and c = the mean over the pixels of the standard deviation
//    (n - 1, all 121 values) of the zero-padded non-overlapping 11x11 block each pixel is in.
//
// Local moments are accumulated in double precision on HDR values shifted by a local offset;
// windows whose HDR variance would still lose more than ~1e-5 of its value to cancellation are
// recomputed directly with centred sums, so a constant window has exactly zero deviation.
// Phi is tabulated (|error| < 1e-10). On real images the result agrees with direct double
// window sums to ~1e-9 in Q and S. Results are bit-identical at every thread count.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "hdrtone/image.hpp"

namespace hdrtone {

struct TmqiResult {
    double q = 0;  // eq. 10
    double s = 0;  // structural fidelity, eq. 6
    double n = 0;  // statistical naturalness, eq. 9
    // S_f for f = 16, 8, 4, 2, 1 (finest first); NaN for a scale left out (image too small).
    std::array<double, 5> s_scales{};
    int scale_count = 0;  // scales actually used (5 for images of 161x161 or more)
};

// hdr: linear RGB, finite values (any scale). ldr: the 8-bit result as hdrtone loads it (code
// values / 255 in [0, 1]); every value must be k/255 for an integer k in [0, 255] within 1e-3 of
// a code step. s_map (optional): the finest scale's local structural-fidelity map s of eq. 5,
// resized to width * height floats, row-major; the 5-pixel border outside the valid region
// holds the nearest valid value (replicated).
// Throws std::invalid_argument when the sizes differ, an image is smaller than 11x11, an LDR
// value is not an 8-bit code value, or an HDR value is not finite.
TmqiResult tmqi(const Image& hdr, const Image& ldr, std::vector<float>* s_map = nullptr);

// The same with the LDR given as 8-bit RGB code values, interleaved, row-major, 3 per pixel
// (throws std::invalid_argument unless ldr_rgb.size() == 3 * hdr.pixel_count()).
TmqiResult tmqi(const Image& hdr, std::span<const std::uint8_t> ldr_rgb,
                std::vector<float>* s_map = nullptr);

// 8-bit code values of an image holding k/255 values, as tmqi() reads them (throws
// std::invalid_argument naming x, y, channel and value for anything else).
std::vector<std::uint8_t> ldr_code_values(const Image& ldr);

// round(clamp(v, 0, 1) * 255) of display-encoded values (NaN counts as 0): the 8-bit image an
// LDR file writer would store.
std::vector<std::uint8_t> quantise_8bit(const Image& encoded);

}  // namespace hdrtone
