// SPDX-License-Identifier: MIT
#pragma once
// Pieces of PNG (ISO/IEC 15948, W3C PNG 2nd edition) shared by the reader and the writer.

#include <array>
#include <cstdint>
#include <cstdlib>
#include <string_view>

namespace hdrtone::io::png {

// Section 5.2: the eight signature bytes.
constexpr std::array<unsigned char, 8> signature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

// Section 11.2.2 (IHDR colour types) and the number of samples of each.
enum ColourType : std::uint8_t { grey = 0, rgb = 2, palette = 3, grey_alpha = 4, rgba = 6 };

constexpr int samples_per_pixel(int colour_type) {
    switch (colour_type) {
        case grey:
            return 1;
        case rgb:
            return 3;
        case palette:
            return 1;
        case grey_alpha:
            return 2;
        case rgba:
            return 4;
        default:
            return 0;
    }
}

constexpr std::string_view colour_type_name(int colour_type) {
    switch (colour_type) {
        case grey:
            return "greyscale";
        case rgb:
            return "RGB";
        case palette:
            return "palette";
        case grey_alpha:
            return "greyscale + alpha";
        case rgba:
            return "RGBA";
        default:
            return "invalid";
    }
}

// Section 9.2: filter types 0-4 and the Paeth predictor of a (left), b (above), c (above left).
enum Filter : std::uint8_t { none = 0, sub = 1, up = 2, average = 3, paeth = 4 };

inline unsigned char paeth_predictor(int a, int b, int c) {
    const int p = a + b - c;
    const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
    if (pa <= pb && pa <= pc) return static_cast<unsigned char>(a);
    if (pb <= pc) return static_cast<unsigned char>(b);
    return static_cast<unsigned char>(c);
}

// Section 8.2: the seven Adam7 passes, as first column/row and column/row step.
struct Pass {
    int x0, y0, dx, dy;
};
constexpr std::array<Pass, 7> adam7{{{0, 0, 8, 8},
                                     {4, 0, 8, 8},
                                     {0, 4, 4, 8},
                                     {2, 0, 4, 4},
                                     {0, 2, 2, 4},
                                     {1, 0, 2, 2},
                                     {0, 1, 1, 2}}};

// Pixels of a pass along a line of `size` pixels.
constexpr std::uint64_t pass_extent(std::uint64_t size, int first, int step) {
    return size > static_cast<std::uint64_t>(first)
               ? (size - static_cast<std::uint64_t>(first) + static_cast<std::uint64_t>(step) - 1) /
                     static_cast<std::uint64_t>(step)
               : 0;
}

}  // namespace hdrtone::io::png
