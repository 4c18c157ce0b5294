// SPDX-License-Identifier: MIT
// The hostile corpus (tests/corpus, one test per file) through the command line: convert and an
// operator both exit with status 1 and one line on stderr that names the file and the byte, and
// leave no output file (nor a temporary one) behind.

#include <gtest/gtest.h>

#include <algorithm>

#include "support/corpus.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

class CorpusCli : public testing::TestWithParam<std::string> {};

TEST_P(CorpusCli, ExitsWithStatusOneOneLineAndNoOutput) {
    test::TempDir tmp;
    const std::string in = (test::corpus_dir() / GetParam()).string();
    const std::vector<std::vector<std::string>> runs{
        {"convert", in, (tmp / "out.pfm").string()},
        {"convert", in, (tmp / "out.hdr").string()},
        {"reinhard02", in, (tmp / "out.bmp").string()},
        {"info", in},
    };
    for (const auto& args : runs) {
        SCOPED_TRACE(args[0] + " " + args.back());
        const auto r = test::run_tool("hdrtone", args);
        EXPECT_EQ(r.status, 1) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_EQ(r.err.find("hdrtone " + args[0] + ": " + in), 0u) << r.err;
        EXPECT_NE(r.err.find("(byte "), std::string::npos) << r.err;
    }
    EXPECT_TRUE(std::filesystem::is_empty(tmp.path())) << "output or temporary files left behind";
}

INSTANTIATE_TEST_SUITE_P(Files, CorpusCli, testing::ValuesIn(test::corpus_files()),
                         [](const auto& info) { return test::corpus_test_name(info.param); });

}  // namespace
}  // namespace hdrtone
