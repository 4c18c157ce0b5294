// SPDX-License-Identifier: MIT
// hdrtone view, the C++ side: the page's size against the same image as a Radiance .hdr, the
// operator table it embeds (every pointwise or global operator of the registry is live or
// listed as baked-only, with a reason), the statistics it embeds (the library's, mantiuk08's
// contrast counts of every band among them), and errors.
// The page itself is tested in a browser by tests/view/view_test.mjs.

#include <gtest/gtest.h>

#include <charconv>
#include <filesystem>
#include <string>

#include "hdrtone/io.hpp"
#include "hdrtone/registry.hpp"
#include "hdrtone/stats.hpp"
#include "support/test_support.hpp"
#include "tmo/luminance_stats.hpp"
#include "tmo/mantiuk08_model.hpp"

namespace hdrtone {
namespace {

using test::read_bytes;
using test::run_tool;
using test::TempDir;

std::string config_of(const std::string& page) {
    const std::string open = "<script type=\"application/json\" id=\"hdrtone-config\">";
    const auto at = page.find(open);
    EXPECT_NE(at, std::string::npos);
    const auto end = page.find("</script>", at);
    return page.substr(at + open.size(), end - at - open.size());
}

// The entry of operator `name` in the config's operator table, up to its parameters.
std::string operator_entry(const std::string& config, std::string_view name) {
    const auto at = config.find("{\"name\":\"" + std::string(name) + "\",\"summary\"");
    if (at == std::string::npos) return {};
    return config.substr(at, config.find("\"params\"", at) - at);
}

// The number after `"key":` at or after `from` in `text`.
double number_after(const std::string& text, const std::string& key, std::size_t from = 0) {
    const auto at = text.find("\"" + key + "\":", from);
    EXPECT_NE(at, std::string::npos) << key;
    const char* begin = text.data() + at + key.size() + 3;
    double v = 0;
    std::from_chars(begin, text.data() + text.size(), v);
    return v;
}

std::string write_view(const TempDir& dir, const std::string& in, const std::string& name = "view.html") {
    const std::string out = (dir / name).string();
    const auto r = run_tool("hdrtone", {"view", in, out});
    EXPECT_EQ(r.status, 0) << r.err;
    return out;
}

TEST(ViewCli, PageIsAtMostTwiceTheRadianceFile) {
    TempDir dir;
    for (const char* name : {"hdr/empty_warehouse_01_1k.hdr", "hdr/mpi_atrium_3.hdr", "exr/Desk.exr"}) {
        // The same image as .hdr, written by hdrtone (an EXR is converted first).
        const std::string hdr = (dir / "same.hdr").string();
        ASSERT_EQ(run_tool("hdrtone", {"convert", test::data_file(name).string(), hdr, "--force"}).status, 0);
        const std::string page = write_view(dir, test::data_file(name).string());
        const auto page_size = std::filesystem::file_size(page), hdr_size = std::filesystem::file_size(hdr);
        EXPECT_LE(page_size, 2 * hdr_size) << name << ": page " << page_size << " bytes, .hdr " << hdr_size;
    }
}

TEST(ViewCli, EveryPointwiseOrGlobalOperatorIsLiveOrBakedOnlyWithAReason) {
    TempDir dir;
    const std::string config = config_of(read_bytes(write_view(dir, test::data_file("hdr/mpi_atrium_3.hdr").string())));
    int live = 0;
    for (const OperatorSpec* op : operators()) {
        const std::string entry = operator_entry(config, op->name);
        ASSERT_FALSE(entry.empty()) << op->name << " is missing from the page's operator table";
        const bool is_live = entry.find("\"live\":true") != std::string::npos;
        live += is_live;
        if (op->scope == Scope::local) {
            EXPECT_FALSE(is_live) << op->name << " is local and cannot be live";
            continue;
        }
        // A shader (tools/view/shaders/<name>.glsl), or an entry of view.cpp's baked_only list;
        // "no shader" is what the page says of an operator that has neither.
        EXPECT_TRUE(is_live || entry.find("\"baked_only\":\"no shader\"") == std::string::npos)
            << op->name << " is " << scope_name(op->scope)
            << " but has no shader and is not listed as baked-only (tools/cli/view.cpp)";
        // Each parameter of a live operator is in the table with its range.
        if (is_live) {
            for (const ParamSpec& p : op->params)
                EXPECT_NE(config.find("{\"name\":\"" + std::string(p.name) + "\""), std::string::npos) << p.name;
        }
    }
    EXPECT_GE(live, 10);
}

TEST(ViewCli, EmbedsTheLibrarysStatistics) {
    TempDir dir;
    const std::string in = test::data_file("hdr/empty_warehouse_01_1k.hdr").string();
    const std::string config = config_of(read_bytes(write_view(dir, in)));
    const Image image = read_image(in).image;
    EXPECT_EQ(number_after(config, "max_value"), static_cast<double>(max_value(image)));
    const auto at = config.find("\"drago03\":{\"delta\"");
    ASSERT_NE(at, std::string::npos);
    const tmo::LuminanceStats st = tmo::luminance_stats(image, 1e-4);
    EXPECT_EQ(number_after(config, "log_average", at), st.log_average);
    EXPECT_EQ(number_after(config, "max", at), st.max);
    EXPECT_EQ(config.find("\"width\":1024,\"height\":512") != std::string::npos, true);
}

// mantiuk08's counts of band f as the page has them: {"x0":A,"x1":B,"c":[...]} per band, the
// counts of nodes A..B contrast bin after contrast bin. Returns the counts of every band.
std::vector<std::vector<double>> mantiuk08_bands(const std::string& config) {
    std::vector<std::vector<double>> bands;
    auto at = config.find("\"mantiuk08\":{\"bands\":[");
    EXPECT_NE(at, std::string::npos);
    const auto end = config.find("]}]}", at);
    for (at = config.find("{\"x0\":", at); at < end; at = config.find("{\"x0\":", at + 1)) {
        const int x0 = static_cast<int>(number_after(config, "x0", at)), x1 = static_cast<int>(number_after(config, "x1", at));
        std::vector<double> band(static_cast<std::size_t>(tmo::m08::contrast_bins) * tmo::m08::node_count, 0.0);
        const char* p = config.data() + config.find("\"c\":[", at) + 5;
        for (int g = 0; g < tmo::m08::contrast_bins; ++g)
            for (int x = x0; x <= x1; ++x) {
                ++p;  // '[' or ','
                p = std::from_chars(p, config.data() + config.size(), band[g * tmo::m08::node_count + x]).ptr;
            }
        bands.push_back(std::move(band));
    }
    return bands;
}

TEST(ViewCli, EmbedsMantiuk08sCountsOfEveryBand) {
    // A band's counts do not depend on the pixels per degree, which only sets how many bands the
    // curve uses: the page's bands are the library's at 30 ppd (4 bands) and at 3000 (all 9).
    TempDir dir;
    const std::string in = test::data_file("hdr/mpi_atrium_3.hdr").string();
    const auto bands = mantiuk08_bands(config_of(read_bytes(write_view(dir, in))));
    const Image image = read_image(in).image;
    ASSERT_EQ(bands.size(), 9u);
    for (const double ppd : {30.0, 3000.0}) {
        const tmo::m08::ConditionalDensity c = tmo::m08::conditional_density(image, ppd, false);
        ASSERT_LE(c.bands, 9);
        double total = 0;
        for (int f = 0; f < c.bands; ++f)
            for (int x = 0; x < tmo::m08::node_count; ++x)
                for (int g = 0; g < tmo::m08::contrast_bins; ++g) {
                    const double v = bands[f][g * tmo::m08::node_count + x];
                    ASSERT_EQ(v, c.at(x, g, f)) << "ppd " << ppd << " band " << f << " node " << x << " bin " << g;
                    if (g != tmo::m08::contrast_centre && bands[f][tmo::m08::contrast_centre * tmo::m08::node_count + x] != 0)
                        total += v;
                }
        EXPECT_EQ(total, c.total) << ppd;  // the page's total (js/mantiuk08.js, m08Total)
        EXPECT_GT(total, 0);
    }
}

TEST(ViewCli, BakesRequestedOperatorsAndCompareImages) {
    TempDir dir;
    const std::string in = test::data_file("hdr/mpi_atrium_3.hdr").string();
    const std::string out = (dir / "b.html").string();
    ASSERT_EQ(run_tool("hdrtone", {"view", in, out, "--bake", "durand02,mantiuk08", "--compare", in}).status, 0);
    const std::string page = read_bytes(out);
    EXPECT_NE(config_of(page).find("\"baked\":[\"durand02\",\"mantiuk08\"]"), std::string::npos);
    EXPECT_NE(page.find("class=\"hdrtone-baked-1\""), std::string::npos);
    EXPECT_NE(page.find("class=\"hdrtone-data-1\""), std::string::npos);
    EXPECT_EQ(page.find("class=\"hdrtone-baked-2\""), std::string::npos);
}

TEST(ViewCli, Errors) {
    TempDir dir;
    const std::string out = (dir / "v.html").string();
    EXPECT_EQ(run_tool("hdrtone", {"view"}).status, 2);
    const auto missing = run_tool("hdrtone", {"view", (dir / "none.hdr").string(), out});
    EXPECT_EQ(missing.status, 1);
    EXPECT_NE(missing.err.find("none.hdr"), std::string::npos) << missing.err;
    const auto sizes = run_tool("hdrtone", {"view", test::data_file("hdr/mpi_atrium_3.hdr").string(), out, "--compare",
                                            test::data_file("hdr/empty_warehouse_01_1k.hdr").string()});
    EXPECT_EQ(sizes.status, 2);
    EXPECT_NE(sizes.err.find("sizes must be equal"), std::string::npos) << sizes.err;
    EXPECT_FALSE(std::filesystem::exists(out));
    const std::string in = test::data_file("hdr/mpi_atrium_3.hdr").string();
    EXPECT_EQ(run_tool("hdrtone", {"view", in, in}).status, 2);
    EXPECT_EQ(run_tool("hdrtone", {"view", in, out, "--bogus"}).status, 2);
    const auto bake = run_tool("hdrtone", {"view", in, out, "--bake", "durand02,nope"});
    EXPECT_EQ(bake.status, 2);
    EXPECT_NE(bake.err.find("unknown operator \"nope\""), std::string::npos) << bake.err;
    EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace hdrtone
