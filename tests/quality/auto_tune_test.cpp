// SPDX-License-Identifier: MIT
// The building blocks of --auto: the proxy downscale by hand, the maximiser on functions with
// known maxima (linear and log scales, 1-3 parameters, ties, budget, never below the start), and
// the TMQI search on a real image.

#include "hdrtone/auto_tune.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "hdrtone/color.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "hdrtone/tmo/reinhard02.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

Image ramp(int width, int height) {
    Image img(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < 3; ++c) img.at(x, y)[c] = static_cast<float>(x + 10 * y + 100 * c);
    return img;
}

TEST(ReduceForProxy, AreaAverageBySmallestFactor) {
    const Image img = ramp(5, 3);
    // 15 pixels: max 15 keeps it; max 6 needs k = 2 (3x2 = 6); max 4 needs k = 3 (2x1).
    EXPECT_EQ(reduce_for_proxy(img, 15), img);
    const Image k2 = reduce_for_proxy(img, 6);
    ASSERT_EQ(k2.width(), 3);
    ASSERT_EQ(k2.height(), 2);
    for (int c = 0; c < 3; ++c) {
        // Block (0,0): x 0-1, y 0-1; block (2,0): x 4 only; block (1,1): x 2-3, y 2 only.
        EXPECT_FLOAT_EQ(k2.at(0, 0)[c], (0 + 1 + 10 + 11) / 4.0f + 100 * c);
        EXPECT_FLOAT_EQ(k2.at(2, 0)[c], (4 + 14) / 2.0f + 100 * c);
        EXPECT_FLOAT_EQ(k2.at(1, 1)[c], (22 + 23) / 2.0f + 100 * c);
        EXPECT_FLOAT_EQ(k2.at(2, 1)[c], 24.0f + 100 * c);
    }
    const Image k3 = reduce_for_proxy(img, 4);
    ASSERT_EQ(k3.width(), 2);
    ASSERT_EQ(k3.height(), 1);
    EXPECT_FLOAT_EQ(k3.at(1, 0)[0], (3 + 4 + 13 + 14 + 23 + 24) / 6.0f);
    EXPECT_THROW(reduce_for_proxy(img, 0), std::invalid_argument);
    // 2048x1024 under 500000: k = 2 gives 524288 pixels, too many; k = 3 gives 683x342.
    const Image big(2048, 1024);
    const Image proxy = reduce_for_proxy(big);
    EXPECT_EQ(proxy.width(), 683);
    EXPECT_EQ(proxy.height(), 342);
}

TEST(ReduceForProxy, SameAtOneAndFourThreads) {
    const Image img = read_image(test::data_file("hdr/kiara_1_dawn_1k.hdr")).image;
    set_thread_limit(1);
    const Image one = reduce_for_proxy(img, 60000);
    set_thread_limit(4);
    const Image four = reduce_for_proxy(img, 60000);
    set_thread_limit(0);
    EXPECT_EQ(one, four);
    EXPECT_LE(one.pixel_count(), 60000u);
}

TEST(Maximise, OneParameterQuadratic) {
    const std::vector<TuneParam> box{{.min = 0, .max = 1, .start = 0.9}};
    int calls = 0;
    const auto best = maximise(
        box,
        [&](std::span<const double> v) {
            ++calls;
            return -(v[0] - 0.3) * (v[0] - 0.3);
        },
        40);
    ASSERT_EQ(best.size(), 1u);
    EXPECT_NEAR(best[0], 0.3, 1e-3);
    EXPECT_LE(calls, 40);
}

TEST(Maximise, LogScaleAndTwoParameters) {
    // Peak at a = 3 (on a log range 0.1..100) and b = 0.7.
    const std::vector<TuneParam> box{{.min = 0.1, .max = 100, .start = 1, .log_scale = true},
                                     {.min = 0, .max = 1, .start = 0.2}};
    int calls = 0;
    auto f = [&](std::span<const double> v) {
        ++calls;
        EXPECT_GE(v[0], 0.1);
        EXPECT_LE(v[0], 100);
        const double la = std::log10(v[0]) - std::log10(3.0);
        return -la * la - (v[1] - 0.7) * (v[1] - 0.7);
    };
    const MaximiseResult r = maximise_detailed(box, f, 50);
    EXPECT_NEAR(std::log10(r.values[0]), std::log10(3.0), 0.01);
    EXPECT_NEAR(r.values[1], 0.7, 0.01);
    EXPECT_EQ(r.evaluations, calls);
    EXPECT_LE(calls, 50);
}

TEST(Maximise, ThreeParameters) {
    const std::vector<TuneParam> box{{.min = -1, .max = 1, .start = 0},
                                     {.min = -1, .max = 1, .start = 0},
                                     {.min = 1, .max = 1000, .start = 10, .log_scale = true}};
    auto f = [](std::span<const double> v) {
        return -std::pow(v[0] - 0.4, 2) - 2 * std::pow(v[1] + 0.6, 2) -
               std::pow(std::log10(v[2]) - 2.5, 2);
    };
    const MaximiseResult r = maximise_detailed(box, f, 60);
    EXPECT_NEAR(r.values[0], 0.4, 0.03);
    EXPECT_NEAR(r.values[1], -0.6, 0.03);
    EXPECT_NEAR(std::log10(r.values[2]), 2.5, 0.03);
    EXPECT_GT(r.score, f(std::vector<double>{0, 0, 10}));
    EXPECT_LE(r.evaluations, 60);
}

TEST(Maximise, NeverBelowTheStartAndTiesKeepIt) {
    // Constant: every point ties, the start wins.
    const std::vector<TuneParam> box{{.min = 0, .max = 10, .start = 7.25}};
    EXPECT_EQ(maximise(
                  box, [](std::span<const double>) { return 1.0; }, 30),
              std::vector<double>{7.25});
    // The start is a narrow peak no grid point comes near: kept.
    auto spike = [](std::span<const double> v) { return std::abs(v[0] - 7.25) < 1e-9 ? 1.0 : 0.0; };
    EXPECT_EQ(maximise(box, spike, 30), std::vector<double>{7.25});
    // NaN scores never win; a budget of 1 scores the start only.
    int calls = 0;
    auto nan_elsewhere = [&](std::span<const double> v) {
        ++calls;
        return v[0] == 7.25 ? 0.0 : std::nan("");
    };
    EXPECT_EQ(maximise(box, nan_elsewhere, 20), std::vector<double>{7.25});
    calls = 0;
    EXPECT_EQ(maximise(box, nan_elsewhere, 1), std::vector<double>{7.25});
    EXPECT_EQ(calls, 1);
}

TEST(Maximise, FindsTheBetterOfTwoPeaksAndIsDeterministic) {
    // A broad local peak at the start (0.1) and a higher one at 0.75.
    const std::vector<TuneParam> box{{.min = 0, .max = 1, .start = 0.1}};
    std::vector<double> seen1, seen2;
    auto f = [](std::span<const double> v) {
        return 0.5 * std::exp(-std::pow((v[0] - 0.1) / 0.1, 2)) +
               std::exp(-std::pow((v[0] - 0.75) / 0.08, 2));
    };
    const auto a = maximise(
        box,
        [&](std::span<const double> v) {
            seen1.push_back(v[0]);
            return f(v);
        },
        40);
    const auto b = maximise(
        box,
        [&](std::span<const double> v) {
            seen2.push_back(v[0]);
            return f(v);
        },
        40);
    EXPECT_NEAR(a[0], 0.75, 1e-3);
    EXPECT_EQ(seen1, seen2);
    EXPECT_EQ(a, b);
}

TEST(Maximise, AFixedParameterStaysAndSmallBudgetsAreKept) {
    // min == max: the parameter is passed through unchanged while the other is searched.
    const std::vector<TuneParam> box{{.min = 2.5, .max = 2.5, .start = 2.5},
                                     {.min = 0, .max = 1, .start = 0}};
    for (int budget : {1, 2, 3, 5, 8, 13}) {
        int calls = 0;
        const MaximiseResult r = maximise_detailed(
            box,
            [&](std::span<const double> v) {
                ++calls;
                EXPECT_EQ(v[0], 2.5);
                return -std::abs(v[1] - 0.6);
            },
            budget);
        EXPECT_EQ(calls, r.evaluations);
        EXPECT_LE(calls, budget);
        EXPECT_EQ(r.values[0], 2.5);
        EXPECT_GE(r.score, -0.6);  // never below the start
        if (budget >= 8) {
            EXPECT_NEAR(r.values[1], 0.6, 0.2) << budget;
        }
    }
}

TEST(Maximise, RefusesBadBoxes) {
    auto f = [](std::span<const double>) { return 0.0; };
    EXPECT_THROW(maximise({}, f, 10), std::invalid_argument);
    const std::vector<TuneParam> four(4, TuneParam{0, 1, 0.5, false});
    EXPECT_THROW(maximise(four, f, 10), std::invalid_argument);
    const std::vector<TuneParam> ok{{0, 1, 0.5, false}};
    EXPECT_THROW(maximise(ok, f, 0), std::invalid_argument);
    const std::vector<TuneParam> outside{{0, 1, 2, false}};
    EXPECT_THROW(maximise(outside, f, 10), std::invalid_argument);
    const std::vector<TuneParam> log0{{0, 1, 0.5, true}};
    EXPECT_THROW(maximise(log0, f, 10), std::invalid_argument);
    const std::vector<TuneParam> inverted{{1, 0, 0.5, false}};
    EXPECT_THROW(maximise(inverted, f, 10), std::invalid_argument);
}

std::vector<std::uint8_t> reinhard_ldr(const Image& img, double key) {
    Image out = tmo::reinhard02(img, {.key = static_cast<float>(key)});
    for (float& v : out.values()) v = encode_srgb(std::clamp(v, 0.0f, 1.0f));
    return quantise_8bit(out);
}

TEST(TuneTmqi, ImprovesOnAPoorStartOnARealImage) {
    const Image hdr = read_image(test::data_file("hdr/kiara_1_dawn_1k.hdr")).image;
    // A very dark start (key 0.02): the search must find a clearly better key.
    const std::vector<TuneParam> box{{.min = 0.01, .max = 1.0, .start = 0.02, .log_scale = true}};
    int renders = 0;
    const LdrRenderer render = [&](const Image& proxy, std::span<const double> v) {
        ++renders;
        EXPECT_EQ(proxy.pixel_count(), 342u * 171u);  // 1024x512 under 60000: k = 3
        return reinhard_ldr(proxy, v[0]);
    };
    const TmqiTuneResult r = tune_tmqi(hdr, box, render, 25, 60000);
    EXPECT_EQ(r.proxy_width, 342);
    EXPECT_EQ(r.proxy_height, 171);
    EXPECT_EQ(r.evaluations, renders);
    EXPECT_LE(renders, 25);
    EXPECT_GT(r.best.q, r.start.q + 0.01);
    EXPECT_GT(r.values[0], 0.02);
    // The reported scores are those of the chosen and the start renders.
    const Image proxy = reduce_for_proxy(hdr, 60000);
    EXPECT_EQ(r.best.q, tmqi(proxy, reinhard_ldr(proxy, r.values[0])).q);
    EXPECT_EQ(r.start.q, tmqi(proxy, reinhard_ldr(proxy, 0.02)).q);
    // No key of a fine sweep scores much above the one found.
    double sweep_best = 0;
    for (double lk = -2; lk <= 0; lk += 0.1)
        sweep_best = std::max(sweep_best, tmqi(proxy, reinhard_ldr(proxy, std::pow(10, lk))).q);
    EXPECT_GE(r.best.q, sweep_best - 1e-3);
    // A proxy below 11x11 is refused.
    EXPECT_THROW(tune_tmqi(hdr, box, render, 5, 100), std::invalid_argument);
}

TEST(TuneTmqi, SameChoiceAtOneAndFourThreads) {
    const Image hdr = read_image(test::data_file("hdr/studio_small_03_1k.hdr")).image;
    const std::vector<TuneParam> box{{.min = 0.02, .max = 1.0, .start = 0.18, .log_scale = true}};
    const LdrRenderer render = [](const Image& proxy, std::span<const double> v) {
        return reinhard_ldr(proxy, v[0]);
    };
    set_thread_limit(1);
    const TmqiTuneResult one = tune_tmqi(hdr, box, render, 15, 60000);
    set_thread_limit(4);
    const TmqiTuneResult four = tune_tmqi(hdr, box, render, 15, 60000);
    set_thread_limit(0);
    EXPECT_EQ(one.values, four.values);
    EXPECT_EQ(one.best.q, four.best.q);
    EXPECT_EQ(one.evaluations, four.evaluations);
    EXPECT_GE(one.best.q, one.start.q);
}

}  // namespace
}  // namespace hdrtone
