// SPDX-License-Identifier: MIT
// The typed path from a renderer's image to an LDR file: operators mark their results
// display-linear or display-encoded, to_display encodes, and write_image refuses to put
// display-linear values into an LDR file (they would look dark).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hdrtone/color.hpp"
#include "hdrtone/display.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/registry.hpp"
#include "hdrtone/tmo/basic.hpp"
#include "hdrtone/tmo/reinhard02.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

Image scene() {
    Image img(16, 8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x)
            for (int c = 0; c < 3; ++c) img.at(x, y)[c] = 0.01f * static_cast<float>((x + 1) * (y + 1) * (c + 1));
    return img;
}

TEST(DisplayKind, OperatorsSayWhatTheyReturn) {
    EXPECT_EQ(scene().kind(), ImageKind::scene_linear);
    EXPECT_EQ(tmo::reinhard02(scene()).kind(), ImageKind::display_linear);
    EXPECT_EQ(tmo::clamp(scene()).kind(), ImageKind::display_encoded);
    // Every registry operator's own result has the kind its entry declares, and through the
    // pipeline (which encodes display-linear results) every one ends display-encoded.
    for (const OperatorSpec* op : operators()) {
        ToneMapReport report;
        const Image own = op->apply(scene(), default_values(*op), op->params, report);
        EXPECT_EQ(own.kind(), op->output == OutputKind::display_linear ? ImageKind::display_linear
                                                                       : ImageKind::display_encoded)
            << op->name;
        EXPECT_EQ(tone_map(*op, scene(), default_values(*op)).kind(), ImageKind::display_encoded) << op->name;
    }
}

TEST(DisplayKind, ToDisplayEncodesWithTheSrgbCurve) {
    const Image linear = tmo::reinhard02(scene());
    const Image encoded = to_display(linear, Encoding{});
    EXPECT_EQ(encoded.kind(), ImageKind::display_encoded);
    for (std::size_t i = 0; i < linear.value_count(); ++i)
        EXPECT_NEAR(encoded.values()[i], std::min(encode_srgb(linear.values()[i]), 1.0f), 1e-6) << i;
    const Image gamma = to_display(linear, {.kind = Encoding::Kind::gamma, .gamma = 2.0});
    EXPECT_NEAR(gamma.values()[5], std::sqrt(linear.values()[5]), 1e-6);
}

TEST(DisplayKind, LdrFilesRefuseDisplayLinearValues) {
    test::TempDir tmp;
    const Image linear = tmo::reinhard02(scene());
    EXPECT_THROW(write_image(tmp / "dark.png", linear), UsageError);
    EXPECT_THROW(write_image(tmp / "dark.ppm", linear, {.range = Range::ldr}), UsageError);
    EXPECT_FALSE(std::filesystem::exists(tmp / "dark.png"));
    // HDR formats keep them as they are; encoded values go anywhere.
    EXPECT_NO_THROW(write_image(tmp / "linear.pfm", linear));
    EXPECT_NO_THROW(write_image(tmp / "ok.png", to_display(linear)));
    // An LDR file loads as display-encoded values and converts to another LDR file.
    const Image png = read_image(tmp / "ok.png").image;
    EXPECT_EQ(png.kind(), ImageKind::display_encoded);
    EXPECT_NO_THROW(write_image(tmp / "ok.bmp", png));
}

}  // namespace
}  // namespace hdrtone
