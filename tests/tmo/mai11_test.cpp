// SPDX-License-Identifier: MIT
// mai11 against hand-computed curves and against a straightforward implementation of the
// paper's closed form written here (std::log10, a plain histogram, the slopes, a cumulative sum,
// linear interpolation), on a real image; properties (per channel, monotone, [0, 1], threads).

#include "hdrtone/tmo/mai11.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "support/test_support.hpp"

namespace hdrtone::tmo {
namespace {

Image grey(const std::vector<float>& values) {
    Image img(static_cast<int>(values.size()), 1);
    for (std::size_t i = 0; i < values.size(); ++i)
        for (int c = 0; c < 3; ++c) img.at(static_cast<int>(i), 0)[c] = values[i];
    return img;
}

// The paper's curve, written out: p_k over 0.1-decade bins from -6, rise p_k^(1/3) / sum.
struct ReferenceCurve {
    std::vector<double> nodes;
    explicit ReferenceCurve(const Image& img) {
        std::vector<double> count(150, 0.0);
        double n = 0;
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x) {
                const auto p = img.at(x, y);
                const double l = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
                const int bin = static_cast<int>(std::floor((std::log10(std::max(l, 1e-5)) + 6.0) / 0.1));
                if (bin >= 0 && bin < 150) count[bin] += 1, n += 1;
            }
        double sum = 0;
        for (double c : count) sum += std::cbrt(c / n);
        nodes.push_back(0.0);
        for (double c : count) nodes.push_back(nodes.back() + std::cbrt(c / n) / sum);
    }
    double operator()(double v) const {
        const double t = (std::log10(std::max(v, 1e-5)) + 6.0) / 0.1;
        if (t <= 0) return nodes.front();
        if (t >= 150) return nodes.back();
        const int i = static_cast<int>(t);
        return nodes[i] + (nodes[i + 1] - nodes[i]) * (t - i);
    }
};

TEST(Mai11, TwoLevelsByHand) {
    // Half the pixels at 1 cd/m^2 (bin 60, [0, 0.1) decades), half at 100 (bin 80): equal
    // probabilities, so each bin rises by 1/2 and the curve is flat between them.
    const Image out = mai11(grey({1.0f, 100.0f, 1.0f, 100.0f}));
    EXPECT_NEAR(out.at(0, 0)[0], 0.0f, 1e-5);   // the left edge of bin 60
    EXPECT_NEAR(out.at(1, 0)[0], 0.5f, 1e-5);   // the left edge of bin 80: bin 60 done
    const Mai11Curve curve = mai11_curve(mai11_histogram(grey({1.0f, 100.0f})));
    EXPECT_NEAR(curve(std::pow(10.0f, 0.05f)), 0.25f, 1e-5);  // half way through bin 60
    EXPECT_NEAR(curve(10.0f), 0.5f, 1e-5);                     // flat between the bins
    EXPECT_NEAR(curve(std::pow(10.0f, 2.1f)), 1.0f, 1e-5);     // the end of bin 80
    EXPECT_NEAR(curve(0.0f), 0.0f, 1e-6);
    EXPECT_NEAR(curve(1e12f), 1.0f, 1e-6);
}

TEST(Mai11, CubeRootSlopesByHand) {
    // Probabilities 1/9 and 8/9: cube roots 1/3 and 2/3, so the rises are 1/3 and 2/3.
    std::vector<float> v(9, 10.0f);  // bin 70
    v[0] = 0.1f;                     // bin 50
    const Mai11Curve curve = mai11_curve(mai11_histogram(grey(v)));
    EXPECT_NEAR(curve(std::pow(10.0f, -0.9f)), 1.0f / 3.0f, 1e-5);
    EXPECT_NEAR(curve(std::pow(10.0f, 1.05f)), 1.0f / 3.0f + 1.0f / 3.0f, 1e-5);
}

TEST(Mai11, MatchesStraightforwardImplementation) {
    const Image img = read_image(test::data_file("hdr/mpi_atrium_3.hdr")).image;
    const ReferenceCurve ref(img);
    const Image out = mai11(img);
    double worst = 0;
    for (int y = 0; y < img.height(); y += 3)
        for (int x = 0; x < img.width(); x += 3)
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(out.at(x, y)[c] - ref(img.at(x, y)[c])));
    // float log10 (fast_log2) against std::log10: a pixel at a bin edge may fall in the next bin
    EXPECT_LT(worst, 1e-4);
    EXPECT_EQ(out.kind(), ImageKind::display_encoded);
}

TEST(Mai11, PerChannelMonotoneAndThreadIndependent) {
    const Image img = read_image(test::data_file("hdr/kiara_1_dawn_1k.hdr")).image;
    set_thread_limit(1);
    const Image a = mai11(img);
    set_thread_limit(3);
    const Image b = mai11(img);
    set_thread_limit(0);
    EXPECT_TRUE(a == b);
    const Mai11Curve curve = mai11_curve(mai11_histogram(img));
    float prev = -1;
    for (float v = 1e-7f; v < 1e10f; v *= 1.01f) {
        const float o = curve(v);
        ASSERT_GE(o, prev) << v;
        ASSERT_LE(o, 1.0f);
        prev = o;
    }
    // per channel: a pixel's R only depends on its R
    for (int x = 0; x < img.width(); x += 97) EXPECT_EQ(a.at(x, 7)[0], curve(img.at(x, 7)[0]));
    EXPECT_TRUE(mai11(Image{}).empty());
}

}  // namespace
}  // namespace hdrtone::tmo
