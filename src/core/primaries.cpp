// SPDX-License-Identifier: MIT
#include "core/primaries.hpp"

#include <cmath>

#include "hdrtone/parallel.hpp"

namespace hdrtone {

namespace {

std::optional<Matrix3> invert(const Matrix3& m) {
    const double a = m[0][0], b = m[0][1], c = m[0][2];
    const double d = m[1][0], e = m[1][1], f = m[1][2];
    const double g = m[2][0], h = m[2][1], i = m[2][2];
    const double A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
    const double det = a * A + b * B + c * C;
    if (!std::isfinite(det) || std::fabs(det) < 1e-12) return std::nullopt;
    Matrix3 r{{{A, -(b * i - c * h), b * f - c * e},
               {B, a * i - c * g, -(a * f - c * d)},
               {C, -(a * h - b * g), a * e - b * d}}};
    for (auto& row : r)
        for (double& v : row) v /= det;
    return r;
}

std::array<double, 3> mul_vec(const Matrix3& m, const std::array<double, 3>& v) {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

// y may be negative (ACES AP0 blue is at y = -0.077), never 0.
bool valid_xy(double x, double y) { return std::isfinite(x) && std::isfinite(y) && std::fabs(y) > 1e-9; }

std::array<double, 3> xy_to_xyz(double x, double y) { return {x / y, 1.0, (1.0 - x - y) / y}; }

}  // namespace

Matrix3 multiply(const Matrix3& a, const Matrix3& b) {
    Matrix3 r{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
    return r;
}

std::optional<Matrix3> rgb_to_xyz(const Chromaticities& c) {
    if (!valid_xy(c.red_x, c.red_y) || !valid_xy(c.green_x, c.green_y) ||
        !valid_xy(c.blue_x, c.blue_y) || !valid_xy(c.white_x, c.white_y))
        return std::nullopt;
    const auto r = xy_to_xyz(c.red_x, c.red_y), g = xy_to_xyz(c.green_x, c.green_y),
               b = xy_to_xyz(c.blue_x, c.blue_y);
    const Matrix3 p{{{r[0], g[0], b[0]}, {r[1], g[1], b[1]}, {r[2], g[2], b[2]}}};
    const auto inverse = invert(p);
    if (!inverse) return std::nullopt;
    // Scale each primary so that R = G = B = 1 is the white point.
    const auto s = mul_vec(*inverse, xy_to_xyz(c.white_x, c.white_y));
    Matrix3 m = p;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m[i][j] *= s[j];
    return m;
}

std::optional<Matrix3> bradford(double xs, double ys, double xd, double yd) {
    if (!valid_xy(xs, ys) || !valid_xy(xd, yd)) return std::nullopt;
    static constexpr Matrix3 cone{{{0.8951, 0.2664, -0.1614},
                                   {-0.7502, 1.7135, 0.0367},
                                   {0.0389, -0.0685, 1.0296}}};
    const auto cone_inverse = invert(cone);
    const auto src = mul_vec(cone, xy_to_xyz(xs, ys)), dst = mul_vec(cone, xy_to_xyz(xd, yd));
    if (!(src[0] != 0 && src[1] != 0 && src[2] != 0)) return std::nullopt;
    Matrix3 scale{};
    for (int i = 0; i < 3; ++i) scale[i][i] = dst[i] / src[i];
    return multiply(*cone_inverse, multiply(scale, cone));
}

std::optional<Matrix3> to_rec709(const Chromaticities& c) {
    const auto from = rgb_to_xyz(c);
    const auto to = rgb_to_xyz(rec709_chromaticities);
    if (!from || !to) return std::nullopt;
    const auto xyz_to_709 = invert(*to);
    if (!xyz_to_709) return std::nullopt;
    Matrix3 xyz = *from;
    const auto& w = rec709_chromaticities;
    if (std::fabs(c.white_x - w.white_x) > 1e-6 || std::fabs(c.white_y - w.white_y) > 1e-6) {
        const auto adapt = bradford(c.white_x, c.white_y, w.white_x, w.white_y);
        if (!adapt) return std::nullopt;
        xyz = multiply(*adapt, xyz);
    }
    return multiply(*xyz_to_709, xyz);
}

bool is_rec709(const Chromaticities& c, double tolerance) {
    const auto& r = rec709_chromaticities;
    const double a[8] = {c.red_x, c.red_y, c.green_x, c.green_y, c.blue_x, c.blue_y, c.white_x, c.white_y};
    const double b[8] = {r.red_x, r.red_y, r.green_x, r.green_y, r.blue_x, r.blue_y, r.white_x, r.white_y};
    for (int i = 0; i < 8; ++i)
        if (!(std::fabs(a[i] - b[i]) <= tolerance)) return false;
    return true;
}

void apply_matrix(Image& image, const Matrix3& m) {
    parallel_for_rows(image.height(), image.width(), [&](const RowChunk& chunk) {
        for (int y = chunk.y0; y < chunk.y1; ++y) {
            auto row = image.row(y);
            for (std::size_t i = 0; i + 2 < row.size(); i += 3) {
                const std::array<double, 3> v{row[i], row[i + 1], row[i + 2]};
                const auto o = mul_vec(m, v);
                row[i] = static_cast<float>(o[0]);
                row[i + 1] = static_cast<float>(o[1]);
                row[i + 2] = static_cast<float>(o[2]);
            }
        }
    });
}

}  // namespace hdrtone
