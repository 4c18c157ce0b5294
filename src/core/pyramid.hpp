// SPDX-License-Identifier: MIT
#pragma once
// Internal: Gaussian pyramids of float planes (Burt and Adelson style) and resampling.
//
// A level is the previous one blurred by the separable [1 2 1] / 4 kernel (mirrored border:
// the pixel at x = -1 is the pixel at x = 0), then decimated by 2 with a 2x2 box average, so
// level k + 1 is floor(w / 2) x floor(h / 2) and pixel (x, y) covers level-k pixels 2x, 2x + 1.

#include <span>
#include <vector>

#include "core/plane.hpp"

namespace hdrtone {

struct PlaneLevel {
    int width = 0;
    int height = 0;
    Plane values;  // row-major
};

// The [1 2 1] / 4 blur along x and y, mirrored borders.
Plane blur121(std::span<const float> plane, int width, int height);
// One pyramid step: blur121, then the 2x2 box decimation (sizes floor(n / 2), at least 1).
PlaneLevel downsample2(std::span<const float> plane, int width, int height);
// Level 0 is a copy of the plane; levels are added while both sides of the next one stay
// >= min_size, and at most max_levels levels in all.
std::vector<PlaneLevel> gaussian_pyramid(std::span<const float> plane, int width, int height,
                                         int min_size, int max_levels = 64);
// The coarse plane enlarged to width x height by pixel replication (fine x -> coarse
// min(x / 2, cw - 1)), then blurred by blur121 (Fattal et al. 2002, section 4's upsampling).
Plane upsample2(std::span<const float> coarse, int cw, int ch, int width, int height);

// The mean of every factor x factor block (edge blocks average the pixels they have): a plane
// of ceil(w / factor) x ceil(h / factor).
PlaneLevel box_downsample(std::span<const float> plane, int width, int height, int factor);
// Bilinear interpolation of a coarse plane made by box_downsample(.., factor) back to
// width x height: coarse pixel i is centred at fine position (i + 0.5) factor - 0.5; positions
// beyond the outermost centres take the border value.
Plane upsample_bilinear(std::span<const float> coarse, int cw, int ch, int width, int height,
                        int factor);

struct BilinearTap {
    int i0, i1;  // the two coarse samples (clamped to the plane)
    float t;     // the weight of i1
};

// The same enlargement one fine row at a time, for passes that consume it row by row without
// a full-size plane: the two coarse rows are blended first (cw values), then interpolated
// along x (so the rounding differs from upsample_bilinear's by an ulp or so).
class BilinearRows {
public:
    BilinearRows(int cw, int ch, int width, int height, int factor);
    // Fine row y into out (width values); work holds cw floats.
    void row(std::span<const float> coarse, int y, float* out, float* work) const;

private:
    int cw_;
    std::vector<BilinearTap> tx_, ty_;
};

}  // namespace hdrtone
