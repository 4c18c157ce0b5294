// SPDX-License-Identifier: MIT
// Mantiuk et al. 2006 contrast equalisation: two properties of the paper's method that
// pfstmo_mantiuk06 -e 2.2.0 does not have (bench/results/2026-12-18_mantiuk06_equalization_pfstmo_bug.md).
// pfstmo scales a zero response vector by cdf / 0 and turns the NaN into a 4-decade target:
// a flat patch becomes a 1.9-decade ramp, and every level's bottom-right corner (both of its
// gradients are the missing edge beyond the border) injects a term into b that drags the
// picture towards that corner. A zero contrast has no direction and keeps size 0 here.

#include "hdrtone/tmo/mantiuk06.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace hdrtone::tmo {
namespace {

constexpr int width = 256, height = 128;
constexpr int patch_x0 = 96, patch_x1 = 160, patch_y0 = 48, patch_y1 = 80;

// Luminance 10^(1.5 sin cos + noise) with a flat patch (every contrast inside exactly 0).
std::vector<float> scene() {
    std::vector<float> lum(static_cast<std::size_t>(width) * height);
    std::uint32_t state = 12345;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            state = state * 1664525u + 1013904223u;
            const double noise = (static_cast<double>(state >> 8) / (1u << 24) - 0.5) * 0.4;
            double l = 1.5 * std::sin(x / 13.0) * std::cos(y / 9.0) + noise;
            if (x >= patch_x0 && x < patch_x1 && y >= patch_y0 && y < patch_y1) l = 0;
            lum[static_cast<std::size_t>(y) * width + x] = static_cast<float>(std::pow(10.0, l));
        }
    return lum;
}

std::vector<float> equalized_log10(std::vector<float> lum) {
    const Mantiuk06Report rep =
        mantiuk06_luminance(lum, width, height, {.factor = 0.1f, .contrast_equalization = true});
    EXPECT_TRUE(rep.converged);
    for (float& v : lum) v = std::log10(v);
    return lum;
}

TEST(Mantiuk06Equalization, FlatPatchStaysFlat) {
    const std::vector<float> out = equalized_log10(scene());
    float lo = 1e9f, hi = -1e9f;
    // The patch minus a 4-pixel margin (coarse levels blur its border).
    for (int y = patch_y0 + 4; y < patch_y1 - 4; ++y)
        for (int x = patch_x0 + 4; x < patch_x1 - 4; ++x) {
            const float v = out[static_cast<std::size_t>(y) * width + x];
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    // Measured 0.04 decades. pfstmo -e 0.1 gives 1.88 on a scene like it (512 x 256,
    // bench/m06_pfstmo_artefacts.py), and this operator 1.37 with pfstmo's 4-decade targets for
    // zero contrasts put into its equalisation.
    EXPECT_LT(hi - lo, 0.2f);
}

TEST(Mantiuk06Equalization, NoPreferredCorner) {
    const std::vector<float> lum = scene();
    const std::vector<float> out = equalized_log10(lum);
    const std::vector<float> rotated(lum.rbegin(), lum.rend());  // 180 degrees
    const std::vector<float> back = equalized_log10(rotated);
    const std::size_t n = out.size();
    // Mean over the image, and the worst of the 32 x 32 block means (pfstmo's corner term moves
    // whole regions; pixel noise averages out in a block).
    constexpr int block = 32;
    std::vector<double> blocks(static_cast<std::size_t>(width / block) * (height / block), 0.0);
    double sum = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * width + x;
            const double d = out[i] - back[n - 1 - i];
            sum += std::abs(d);
            blocks[static_cast<std::size_t>(y / block) * (width / block) + x / block] += d / (block * block);
        }
    double worst = 0;
    for (double b : blocks) worst = std::max(worst, std::abs(b));
    // Forward differences pair a pixel's right and lower edges into one magnitude, so the
    // rotated image's ranks differ a little: measured 0.050 mean, 0.124 worst block (decades);
    // pfstmo -e 0.1 gives 0.31 and 1.30 on the scene like it (512 x 256), this operator
    // 0.17 and 0.39 with pfstmo's targets for zero contrasts (not its corner term, which needs
    // its divergence of the missing edges).
    EXPECT_LT(sum / static_cast<double>(n), 0.1);
    EXPECT_LT(worst, 0.3);
}

}  // namespace
}  // namespace hdrtone::tmo
