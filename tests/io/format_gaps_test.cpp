// SPDX-License-Identifier: MIT
// Three gaps closed in the Radiance and PFM code: Radiance headers with lines before
// "#?RADIANCE", PRIMARIES= (all zero: unspecified, silently; others: converted to Rec. 709
// unless keep_primaries), and grey images written as "Pf".

#include <gtest/gtest.h>

#include <bit>

#include "core/primaries.hpp"
#include "format_bytes.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "io/formats.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using test::field;
using test::span_of;

void expect_same(const Image& a, const Image& b) {
    ASSERT_EQ(a.width(), b.width());
    ASSERT_EQ(a.height(), b.height());
    for (std::size_t i = 0; i < a.values().size(); ++i)
        ASSERT_EQ(std::bit_cast<std::uint32_t>(a.values()[i]), std::bit_cast<std::uint32_t>(b.values()[i])) << i;
}

TEST(RadianceSniff, AcceptsHeaderLinesBeforeTheMagicLine) {
    const std::string original = test::read_bytes(test::data_file("hdr/mpi_atrium_3.hdr"));
    const Image want = decode_image(span_of(original), "a.hdr").image;
    for (const std::string before : {"VIEW= -vtv -vp 0 0 0 -vd 0 1 0\n", "FORMAT=32-bit_rle_rgbe\n",
                                     "# made by a renderer\nSOFTWARE=x\n"}) {
        SCOPED_TRACE(before);
        const std::string moved = before + original;
        ASSERT_TRUE(io::sniff_rgbe(span_of(moved.substr(0, 64))));
        const LoadedImage got = decode_image(span_of(moved), "b.hdr");
        EXPECT_EQ(got.info.format, "rgbe");
        expect_same(got.image, want);
    }
    // FORMAT= first, and no "#?" line at all.
    const std::string bare = "FORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 1\n" + std::string{char(128), char(64), char(32), char(129)};
    ASSERT_TRUE(io::sniff_rgbe(span_of(bare)));
    EXPECT_FLOAT_EQ(decode_image(span_of(bare), "c.hdr").image.at(0, 0)[0], 128.5f / 128);
}

TEST(RadianceSniff, RefusesWhatIsNotRadiance) {
    for (const std::string& head : {std::string("P3\n1 1\n255\n0 0 0\n"), std::string("PF\n1 1\n-1\n"),
                                   std::string("VIEW= -vp 0 0 0\n\n#?RADIANCE\n"),  // blank line first: not a header
                                   std::string("hello world\n#?RADIANCE\n"), std::string("FORMAT=32-bit_rle_rg"),
                                   std::string("A=1\nB=2\n") + std::string(60, 'x'), std::string("\x89PNG\r\n\x1a\n", 8),
                                   std::string("#?FOO\n"), std::string("=x\n#?RADIANCE\n")}) {
        EXPECT_FALSE(io::sniff_rgbe(span_of(head.substr(0, 64)))) << head;
    }
    // A header without any magic or FORMAT line, read directly: a clean error.
    const std::string none = "VIEW=x\n\n-Y 1 +X 1\n" + std::string(4, char(128));
    EXPECT_THROW(io::read_rgbe(span_of(none), "d.hdr", {}), Error);
}

TEST(RadiancePrimaries, AllZeroIsUnspecifiedWithoutWarning) {
    const auto path = test::data_file("hdr/kiara_1_dawn_1k.hdr");
    const std::string bytes = test::read_bytes(path);
    ASSERT_NE(bytes.find("PRIMARIES=0 0 0 0 0 0 0 0"), std::string::npos);
    const LoadedImage img = decode_image(span_of(bytes), "k.hdr");
    EXPECT_TRUE(img.warnings.empty()) << img.warnings.front();
    EXPECT_NE(field(img, "PRIMARIES").find("unspecified"), std::string::npos) << field(img, "PRIMARIES");
}

TEST(RadiancePrimaries, AreConvertedToRec709UnlessKept) {
    const std::string original = test::read_bytes(test::data_file("hdr/mpi_atrium_3.hdr"));
    const Image plain = decode_image(span_of(original), "a.hdr").image;
    // Radiance's own default primaries (white E) written out, after the magic line.
    const std::string line = "PRIMARIES= 0.640 0.330 0.290 0.600 0.150 0.060 0.3333 0.3333\n";
    std::string tagged = original;
    tagged.insert(tagged.find('\n') + 1, line);
    ReadOptions keep;
    keep.keep_primaries = true;
    expect_same(decode_image(span_of(tagged), "t.hdr", keep).image, plain);
    const LoadedImage converted = decode_image(span_of(tagged), "t.hdr");
    EXPECT_TRUE(converted.warnings.empty());
    Image want = plain;
    apply_matrix(want, *to_rec709({0.640, 0.330, 0.290, 0.600, 0.150, 0.060, 0.3333, 0.3333}));
    expect_same(converted.image, want);
    // Not all equal to the original: the conversion did something.
    bool differs = false;
    for (std::size_t i = 0; i < want.values().size() && !differs; ++i) differs = want.values()[i] != plain.values()[i];
    EXPECT_TRUE(differs);
    // Nonsense primaries: a warning, values kept.
    std::string bad = original;
    bad.insert(bad.find('\n') + 1, "PRIMARIES=1 0 1 0 1 0 1 0\n");
    const LoadedImage kept = decode_image(span_of(bad), "b.hdr");
    ASSERT_EQ(kept.warnings.size(), 1u);
    EXPECT_NE(kept.warnings[0].find("PRIMARIES"), std::string::npos);
    expect_same(kept.image, plain);
}

TEST(PfmGrey, GreyComesBackAsPf) {
    const auto path = test::data_file("pfm/rstats-gray.pfm");
    const std::string bytes = test::read_bytes(path);
    ASSERT_EQ(bytes.substr(0, 2), "Pf");
    const Image grey = decode_image(span_of(bytes), "g.pfm").image;
    const auto out = encode_image(grey, *find_format("pfm"));
    ASSERT_EQ(std::string(out.begin(), out.begin() + 2), "Pf");
    const std::size_t header = std::string(out.begin(), out.end()).find("-1\n") + 3;
    EXPECT_EQ(out.size() - header, static_cast<std::size_t>(grey.width()) * grey.height() * 4);
    expect_same(decode_image(out, "back.pfm").image, grey);
    // One pixel with a colour: PF.
    Image colour = grey;
    colour.at(grey.width() - 1, grey.height() - 1)[2] += 1.0f;
    const auto out2 = encode_image(colour, *find_format("pfm"));
    EXPECT_EQ(std::string(out2.begin(), out2.begin() + 2), "PF");
    expect_same(decode_image(out2, "back2.pfm").image, colour);
    // -0 against 0 is a colour difference in bits: PF, so the bits survive.
    Image zero(2, 1);
    zero.at(1, 0)[0] = -0.0f;
    const auto out3 = encode_image(zero, *find_format("pfm"));
    EXPECT_EQ(std::string(out3.begin(), out3.begin() + 2), "PF");
}

}  // namespace
}  // namespace hdrtone
