// SPDX-License-Identifier: MIT
// hdrtone score, hdrtone rank and `--auto` on real images: the printed numbers are the library's,
// usage errors exit 2 naming the files, --map is a checked output, rank is sorted by Q, and
// --auto scores no lower than the defaults, is the same at 1 and 2 threads, and prints a
// fragment that repeats its output byte for byte.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "hdrtone/auto_tune.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/registry.hpp"
#include "hdrtone/tmqi.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using test::read_bytes;
using test::run_tool;
using test::TempDir;

// "NAME value" lines of `hdrtone score` as numbers.
std::map<std::string, double> parse_lines(const std::string& out) {
    std::map<std::string, double> m;
    std::istringstream in(out);
    std::string name, value;
    while (in >> name >> value) {
        if (value != "unused") m[name] = std::stod(value);
    }
    return m;
}

// Tone-maps a real image to an 8-bit PNG with the tool; returns its path.
std::string tone_mapped(const TempDir& dir, const std::string& image, const std::string& op,
                        const std::vector<std::string>& extra = {}) {
    const std::string out = (dir / (op + ".png")).string();
    std::vector<std::string> args{test::data_file(image).string(), out};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_tool("hdrtone", [&] {
        std::vector<std::string> a{op};
        a.insert(a.end(), args.begin(), args.end());
        return a;
    }());
    EXPECT_EQ(r.status, 0) << r.err;
    return out;
}

TEST(ScoreCli, PrintsTheLibrarysQSN) {
    TempDir dir;
    const std::string hdr = test::data_file("hdr/kiara_1_dawn_1k.hdr").string();
    const std::string ldr = tone_mapped(dir, "hdr/kiara_1_dawn_1k.hdr", "drago03");
    const auto r = run_tool("hdrtone", {"score", hdr, ldr, "--verbose"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto printed = parse_lines(r.out);
    const TmqiResult lib = tmqi(read_image(hdr).image, read_image(ldr).image);
    ASSERT_EQ(printed.count("Q"), 1u) << r.out;
    EXPECT_NEAR(printed.at("Q"), lib.q, 5e-7);
    EXPECT_NEAR(printed.at("S"), lib.s, 5e-7);
    EXPECT_NEAR(printed.at("N"), lib.n, 5e-7);
    const char* names[] = {"S_16", "S_8", "S_4", "S_2", "S_1"};
    for (int f = 0; f < 5; ++f)
        EXPECT_NEAR(printed.at(names[f]), lib.s_scales[f], 5e-7) << names[f];
    // Without --verbose only Q, S, N.
    const auto plain = run_tool("hdrtone", {"score", hdr, ldr});
    EXPECT_EQ(parse_lines(plain.out).size(), 3u) << plain.out;
    // A different tone mapping scores differently: the numbers depend on the LDR.
    const std::string other = tone_mapped(dir, "hdr/kiara_1_dawn_1k.hdr", "clamp");
    const auto r2 = run_tool("hdrtone", {"score", hdr, other});
    ASSERT_EQ(r2.status, 0) << r2.err;
    EXPECT_NE(parse_lines(r2.out).at("Q"), printed.at("Q"));
}

TEST(ScoreCli, UsageErrorsExitTwoNamingTheFiles) {
    TempDir dir;
    const std::string hdr = test::data_file("hdr/kiara_1_dawn_1k.hdr").string();
    const std::string atrium = test::data_file("hdr/mpi_atrium_3.hdr").string();
    const std::string ldr = tone_mapped(dir, "hdr/kiara_1_dawn_1k.hdr", "reinhard02");
    const std::string ldr16 = (dir / "sixteen.png").string();
    ASSERT_EQ(run_tool("hdrtone", {"reinhard02", hdr, ldr16, "--bits", "16"}).status, 0);

    auto expect_usage = [](const test::RunResult& r, const std::vector<std::string>& mentions) {
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_TRUE(r.out.empty()) << r.out;
        // One line of error (the input's own warnings aside).
        std::istringstream lines(r.err);
        int errors = 0;
        for (std::string line; std::getline(lines, line);)
            errors += line.find(": warning: ") == std::string::npos;
        EXPECT_EQ(errors, 1) << r.err;
        for (const std::string& m : mentions) EXPECT_NE(r.err.find(m), std::string::npos) << r.err;
    };
    expect_usage(run_tool("hdrtone", {"score", hdr, ldr16}),
                 {"sixteen.png", "8-bit", "bit depth 16"});
    expect_usage(run_tool("hdrtone", {"score", hdr, atrium}), {"mpi_atrium_3.hdr", "8-bit", "HDR"});
    // Size mismatch: the atrium is 1024x676, the LDR 1024x512.
    expect_usage(run_tool("hdrtone", {"score", atrium, ldr}),
                 {"mpi_atrium_3.hdr", "reinhard02.png", "1024x676", "1024x512"});
    // Below 11x11.
    const std::string tiny_hdr = (dir / "tiny.hdr").string(),
                      tiny_ldr = (dir / "tiny.png").string();
    ASSERT_EQ(run_tool("hdrtone", {"scene", tiny_hdr, "--width", "10", "--height", "12"}).status,
              0);
    ASSERT_EQ(run_tool("hdrtone", {"reinhard02", tiny_hdr, tiny_ldr}).status, 0);
    expect_usage(run_tool("hdrtone", {"score", tiny_hdr, tiny_ldr}),
                 {"tiny.hdr", "tiny.png", "11x11"});
    // Argument count and unknown options.
    EXPECT_EQ(run_tool("hdrtone", {"score", hdr}).status, 2);
    EXPECT_EQ(run_tool("hdrtone", {"score", hdr, ldr, "--bogus"}).status, 2);
    // A missing file is a file error.
    EXPECT_EQ(run_tool("hdrtone", {"score", hdr, (dir / "missing.png").string()}).status, 1);
}

TEST(ScoreCli, MapIsWrittenAndCheckedLikeEveryOutput) {
    TempDir dir;
    const std::string hdr = test::data_file("hdr/potsdamer_platz_1k.hdr").string();
    const std::string ldr = tone_mapped(dir, "hdr/potsdamer_platz_1k.hdr", "reinhard02");
    const std::string map = (dir / "map.png").string();
    const auto r = run_tool("hdrtone", {"score", hdr, ldr, "--map", map, "--verbose"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto printed = parse_lines(r.out);
    const Image m = read_image(map).image;
    ASSERT_EQ(m.width(), 1024);
    ASSERT_EQ(m.height(), 512);
    // Grey, and over the valid region (5-pixel border excluded) its mean is S_16 up to the
    // 8-bit quantisation and the clamping of negative s to 0.
    double sum = 0;
    for (int y = 5; y < m.height() - 5; ++y) {
        for (int x = 5; x < m.width() - 5; ++x) {
            ASSERT_EQ(m.at(x, y)[0], m.at(x, y)[1]);
            ASSERT_EQ(m.at(x, y)[0], m.at(x, y)[2]);
            sum += m.at(x, y)[0];
        }
    }
    const double mean = sum / ((m.width() - 10.0) * (m.height() - 10.0));
    EXPECT_NEAR(mean, printed.at("S_16"), 0.01);

    // --map naming an input is refused before anything is written; the input is unchanged.
    const std::string before = read_bytes(ldr);
    const auto same = run_tool("hdrtone", {"score", hdr, ldr, "--map", ldr});
    EXPECT_EQ(same.status, 2) << same.err;
    EXPECT_NE(same.err.find("is the input file"), std::string::npos) << same.err;
    EXPECT_TRUE(same.out.empty());
    EXPECT_EQ(read_bytes(ldr), before);
    const auto through_dot =
        run_tool("hdrtone", {"score", hdr, ldr, "--map", (dir / "." / "reinhard02.png").string()});
    EXPECT_EQ(through_dot.status, 2) << through_dot.err;
    EXPECT_EQ(read_bytes(ldr), before);
    // An unknown extension is a usage error too.
    EXPECT_EQ(run_tool("hdrtone", {"score", hdr, ldr, "--map", (dir / "map.xyz").string()}).status,
              2);
}

// The rows of `hdrtone rank`: operator name -> Q, in the printed order.
std::vector<std::pair<std::string, double>> rank_rows(const std::string& out) {
    std::vector<std::pair<std::string, double>> rows;
    std::istringstream in(out);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        std::istringstream l(line);
        std::string rank, name;
        double q = 0;
        l >> rank >> name >> q;
        rows.emplace_back(name, q);
    }
    return rows;
}

TEST(RankCli, EveryOperatorSortedByQ) {
    TempDir dir;
    const std::string hdr = test::data_file("hdr/kiara_1_dawn_1k.hdr").string();
    const auto r = run_tool("hdrtone", {"rank", hdr, "--out-dir", (dir / "out").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto rows = rank_rows(r.out);
    ASSERT_EQ(rows.size(), operators().size()) << r.out;
    for (const OperatorSpec* op : operators()) {
        EXPECT_EQ(std::count_if(rows.begin(), rows.end(),
                                [&](const auto& row) { return row.first == op->name; }),
                  1)
            << op->name;
    }
    for (std::size_t i = 1; i < rows.size(); ++i)
        EXPECT_GE(rows[i - 1].second, rows[i].second) << r.out;
    EXPECT_GT(rows.front().second, rows.back().second);
    // The kept PNGs are what was scored: their TMQI is the printed Q.
    const Image src = read_image(hdr).image;
    for (const auto& [name, q] : {rows.front(), rows[rows.size() / 2], rows.back()}) {
        const std::string png = (dir / "out" / (name + ".png")).string();
        EXPECT_NEAR(tmqi(src, read_image(png).image).q, q, 5e-7) << name;
    }
}

TEST(RankCli, OpsSubsetAndUsageErrors) {
    TempDir dir;
    const std::string hdr = test::data_file("hdr/potsdamer_platz_1k.hdr").string();
    const auto r = run_tool("hdrtone", {"rank", hdr, "--ops", "drago03,clamp"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto rows = rank_rows(r.out);
    ASSERT_EQ(rows.size(), 2u) << r.out;
    const auto bad = run_tool("hdrtone", {"rank", hdr, "--ops", "drago03,nosuch"});
    EXPECT_EQ(bad.status, 2);
    EXPECT_NE(bad.err.find("nosuch"), std::string::npos) << bad.err;
    for (const OperatorSpec* op : operators())
        EXPECT_NE(bad.err.find(op->name), std::string::npos) << op->name;
    // --out-dir outputs are checked like outputs: a folder where OP.png is the input.
    std::filesystem::copy_file(hdr, dir / "clamp.png");
    const std::string before = read_bytes(dir / "clamp.png");
    const auto clash = run_tool("hdrtone", {"rank", (dir / "clamp.png").string(), "--ops", "clamp",
                                            "--out-dir", dir.path().string()});
    EXPECT_EQ(clash.status, 2) << clash.err;
    EXPECT_EQ(read_bytes(dir / "clamp.png"), before);
}

// The "--auto: --name value ..." line of stderr, split into its words.
std::vector<std::string> auto_fragment(const std::string& err, const std::string& op) {
    const std::string prefix = "hdrtone " + op + ": --auto: ";
    std::istringstream in(err);
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind(prefix, 0) == 0 && line.compare(prefix.size(), 2, "--") == 0) {
            std::istringstream words(line.substr(prefix.size()));
            std::vector<std::string> v;
            for (std::string w; words >> w;) v.push_back(w);
            return v;
        }
    }
    return {};
}

struct AutoCase {
    const char* op;
    const char* image;
    // Measured: reinhard05 on the atrium gains on the proxy (0.85 -> 0.96) but loses at full
    // size (0.85 -> 0.78), so the full-image check keeps the defaults.
    bool kept_expected = false;
};

class AutoCli : public ::testing::TestWithParam<AutoCase> {};

TEST_P(AutoCli, NoWorseThanDefaultsDeterministicAndRepeatable) {
    const AutoCase c = GetParam();
    const std::string op_name = c.op;
    TempDir dir;
    const std::string hdr = test::data_file(c.image).string();
    const std::string out1 = (dir / "auto1.png").string(), out2 = (dir / "auto2.png").string();
    const std::string def = (dir / "default.png").string(), again = (dir / "again.png").string();
    const auto a1 = run_tool("hdrtone", {op_name, hdr, out1, "--auto", "--threads", "1"});
    ASSERT_EQ(a1.status, 0) << a1.err;
    const auto a2 = run_tool("hdrtone", {op_name, hdr, out2, "--auto", "--threads", "2"});
    ASSERT_EQ(a2.status, 0) << a2.err;
    EXPECT_EQ(a1.err, a2.err);
    EXPECT_EQ(read_bytes(out1), read_bytes(out2));
    const std::vector<std::string> fragment = auto_fragment(a1.err, op_name);
    ASSERT_FALSE(fragment.empty()) << a1.err;
    ASSERT_EQ(fragment.size() % 2, 0u) << a1.err;

    // The fragment instead of --auto: the same bytes.
    std::vector<std::string> args{op_name, hdr, again};
    args.insert(args.end(), fragment.begin(), fragment.end());
    const auto rerun = run_tool("hdrtone", args);
    ASSERT_EQ(rerun.status, 0) << rerun.err;
    EXPECT_EQ(read_bytes(again), read_bytes(out1));

    // Full image: no lower than the defaults.
    ASSERT_EQ(run_tool("hdrtone", {op_name, hdr, def}).status, 0);
    const Image src = read_image(hdr).image;
    const double q_auto = tmqi(src, read_image(out1).image).q;
    const double q_default = tmqi(src, read_image(def).image).q;
    EXPECT_GE(q_auto, q_default) << op_name << " " << c.image;
    // When the full-image check rejects the proxy's choice, the output is the default one.
    if (a1.err.find("values without --auto are kept") != std::string::npos)
        EXPECT_EQ(read_bytes(out1), read_bytes(def));
    else
        EXPECT_EQ(c.kept_expected, false) << a1.err;

    // Proxy: the chosen values, rendered by the library, no lower than the defaults.
    const OperatorSpec& op = *find_operator(op_name);
    ParamValues chosen = default_values(op);
    for (std::size_t i = 0; i < fragment.size(); i += 2)
        set_param(op, chosen, fragment[i].substr(2), fragment[i + 1]);
    const Image proxy = reduce_for_proxy(src, 500000);
    const double p_auto = tmqi(proxy, quantise_8bit(tone_map(op, proxy, chosen))).q;
    const double p_default = tmqi(proxy, quantise_8bit(tone_map(op, proxy, default_values(op)))).q;
    EXPECT_GE(p_auto, p_default);
    std::cerr << op_name << " " << c.image << ": " << a1.err;
}

INSTANTIATE_TEST_SUITE_P(RealImages, AutoCli,
                         ::testing::Values(AutoCase{"reinhard02", "hdr/kiara_1_dawn_1k.hdr"},
                                           AutoCase{"reinhard02", "hdr/mpi_atrium_3.hdr"},
                                           AutoCase{"drago03", "hdr/kiara_1_dawn_1k.hdr"},
                                           AutoCase{"drago03", "hdr/mpi_atrium_3.hdr"},
                                           AutoCase{"reinhard05", "hdr/mpi_atrium_3.hdr", true}),
                         [](const auto& info) {
                             std::string n = std::string(info.param.op) + "_" + info.param.image;
                             for (char& ch : n)
                                 if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                             return n;
                         });

TEST(AutoCliOptions, OnlyForTunableOperatorsAndKeepsGivenValues) {
    TempDir dir;
    const std::string hdr = test::data_file("hdr/potsdamer_platz_1k.hdr").string();
    const std::string out = (dir / "o.png").string();
    // clamp has no tunables: --auto is not one of its options.
    const auto clamp = run_tool("hdrtone", {"clamp", hdr, out, "--auto"});
    EXPECT_EQ(clamp.status, 2);
    EXPECT_NE(clamp.err.find("unknown option --auto"), std::string::npos) << clamp.err;
    // A value given on the command line is kept: --key is not in the fragment, --white is.
    const auto r = run_tool("hdrtone", {"reinhard02", hdr, out, "--auto", "--key", "0.3"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto fragment = auto_fragment(r.err, "reinhard02");
    EXPECT_EQ(std::find(fragment.begin(), fragment.end(), "--key"), fragment.end()) << r.err;
    // Below TMQI's window: a usage error, nothing written.
    const std::string tiny = (dir / "tiny.hdr").string(), tiny_out = (dir / "tiny.png").string();
    ASSERT_EQ(run_tool("hdrtone", {"scene", tiny, "--width", "10", "--height", "40"}).status, 0);
    const auto small = run_tool("hdrtone", {"drago03", tiny, tiny_out, "--auto"});
    EXPECT_EQ(small.status, 2) << small.err;
    EXPECT_NE(small.err.find("11x11"), std::string::npos) << small.err;
    EXPECT_FALSE(std::filesystem::exists(tiny_out));
    const auto help = run_tool("hdrtone", {"drago03", "--help"});
    EXPECT_NE(help.out.find("--auto"), std::string::npos);
    EXPECT_EQ(run_tool("hdrtone", {"gamma", "--help"}).out.find("--auto"), std::string::npos);
}

}  // namespace
}  // namespace hdrtone
