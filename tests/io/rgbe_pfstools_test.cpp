// SPDX-License-Identifier: MIT
// Our RGBE decoder against an independent one: pfstools (`pfsin x.hdr | pfsout x.pfm`, Debian
// package pfstools, installed by scripts/deps.sh). pfstools also divides EXPOSURE out but
// decodes m * 2^(e - 136), without Radiance's +0.5, and goes through XYZ in float: the two
// agree within half an RGBE mantissa step, max(r, g, b) / 256, plus float rounding. Fails (does
// not skip) when pfstools is missing. Uses ../shared/data/hdr. bench/validate_formats.sh runs it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "hdrtone/io.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

// Half a mantissa step relative to the pixel's largest channel, and float noise from pfstools'
// RGB -> XYZ -> RGB.
constexpr double half_step = 0.5 / 128;
constexpr double float_noise = 1e-5;

bool have_pfstools() { return std::system("command -v pfsin >/dev/null && command -v pfsout >/dev/null") == 0; }

Image read_with_pfstools(const std::filesystem::path& hdr, const test::TempDir& tmp) {
    const auto out = tmp / (hdr.stem().string() + "-pfstools.pfm");
    const std::string cmd = "pfsin '" + hdr.string() + "' | pfsout '" + out.string() + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return read_image(out).image;
}

// The largest |a - b| over a pixel's channels relative to that pixel's largest channel of `a`.
double max_relative_error(const Image& a, const Image& b) {
    EXPECT_EQ(a.width(), b.width());
    EXPECT_EQ(a.height(), b.height());
    if (a.width() != b.width() || a.height() != b.height()) return INFINITY;
    double worst = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            auto p = a.at(x, y);
            auto q = b.at(x, y);
            const double m = std::max({p[0], p[1], p[2]});
            for (int c = 0; c < 3; ++c) {
                const double d = std::fabs(double(p[c]) - q[c]);
                worst = std::max(worst, m > 0 ? d / m : (d > 1e-30 ? INFINITY : 0.0));
            }
        }
    return worst;
}

std::vector<std::filesystem::path> real_hdr_files() {
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(test::data_dir() / "hdr"))
        if (e.path().extension() == ".hdr") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

TEST(RgbePfstools, EveryRealFileDecodesLikePfstools) {
    ASSERT_TRUE(have_pfstools()) << "pfstools (pfsin, pfsout) is missing: run scripts/deps.sh";
    test::TempDir tmp;
    auto files = real_hdr_files();
    ASSERT_GE(files.size(), 10u);
    for (const auto& f : files) {
        SCOPED_TRACE(f.string());
        const Image ours = read_image(f).image;
        const double e = max_relative_error(ours, read_with_pfstools(f, tmp));
        std::cout << "decode vs pfstools: " << f.filename().string() << " max relative error " << e << '\n';
        EXPECT_LE(e, half_step + float_noise);
    }
}

TEST(RgbePfstools, WhatWeWriteReadsBackThroughPfstools) {
    ASSERT_TRUE(have_pfstools()) << "pfstools (pfsin, pfsout) is missing: run scripts/deps.sh";
    test::TempDir tmp;
    for (const auto& f : real_hdr_files()) {
        SCOPED_TRACE(f.string());
        const Image original = read_image(f).image;
        const auto written = tmp / f.filename();
        write_image(written, original);
        const Image pfs = read_with_pfstools(written, tmp);
        const double e_read = max_relative_error(read_image(written).image, pfs);
        // pfstools truncates our truncated mantissas once more: within one step of the original.
        const double e_original = max_relative_error(original, pfs);
        std::cout << "written, read by pfstools: " << f.filename().string() << " vs our reading "
                  << e_read << ", vs the original " << e_original << '\n';
        EXPECT_LE(e_read, half_step + float_noise);
        EXPECT_LE(e_original, 2 * half_step + float_noise);
    }
}

}  // namespace
}  // namespace hdrtone
