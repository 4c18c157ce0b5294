// SPDX-License-Identifier: MIT
#pragma once
// RGB colour spaces given by their chromaticities (CIE 1931 xy of the red, green and blue
// primaries and of the white point), as OpenEXR's `chromaticities` attribute and Radiance's
// PRIMARIES= line declare them, and the matrix that takes such RGB to hdrtone's linear
// Rec. 709 / D65. When the white points differ, the matrix includes a Bradford chromatic
// adaptation (Lam 1985; the cone-response matrix as in Lindbloom's and ICC's use), so the
// file's white maps to D65 white.

#include <array>
#include <optional>

#include "hdrtone/image.hpp"

namespace hdrtone {

struct Chromaticities {
    double red_x = 0.64, red_y = 0.33;
    double green_x = 0.30, green_y = 0.60;
    double blue_x = 0.15, blue_y = 0.06;
    double white_x = 0.3127, white_y = 0.3290;
};

// ITU-R BT.709 primaries with the D65 white (OpenEXR's default chromaticities).
inline constexpr Chromaticities rec709_chromaticities{};

using Matrix3 = std::array<std::array<double, 3>, 3>;

// RGB -> XYZ for these chromaticities, white scaled to Y = 1 (SMPTE RP 177).
// nullopt when they do not define a colour space (a y of 0, collinear primaries, non-finite).
std::optional<Matrix3> rgb_to_xyz(const Chromaticities& c);

// Bradford adaptation of XYZ from white (xs, ys) to white (xd, yd).
std::optional<Matrix3> bradford(double xs, double ys, double xd, double yd);

// RGB in `c` -> linear Rec. 709 / D65 RGB (Bradford-adapted when c's white is not D65).
// nullopt when `c` is degenerate (see rgb_to_xyz).
std::optional<Matrix3> to_rec709(const Chromaticities& c);

// True when `c` equals Rec. 709 / D65 within `tolerance` in every coordinate.
bool is_rec709(const Chromaticities& c, double tolerance = 1e-4);

Matrix3 multiply(const Matrix3& a, const Matrix3& b);

// Every pixel p of `image` becomes m * p (in double, rounded once to float); deterministic.
void apply_matrix(Image& image, const Matrix3& m);

}  // namespace hdrtone
