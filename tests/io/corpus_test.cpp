// SPDX-License-Identifier: MIT
// The hostile corpus (tests/corpus) through the library: every file is refused by decode_image
// with one hdrtone::Error naming the file and a byte position, whatever else it throws is a bug.
// The generated broken files of format_bytes.hpp are committed in the corpus too (checked here).

#include <gtest/gtest.h>

#include <set>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "io/format_bytes.hpp"
#include "support/corpus.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

class Corpus : public testing::TestWithParam<std::string> {};

TEST_P(Corpus, IsRefusedWithOneLineErrorNamingFileAndByte) {
    const std::string name = GetParam();
    const std::string bytes = test::read_bytes(test::corpus_dir() / name);
    try {
        decode_image(test::span_of(bytes), name);
        FAIL() << "decoded without an error";
    } catch (const Error& e) {
        EXPECT_EQ(e.path(), name);
        EXPECT_TRUE(e.has_position()) << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).rfind(name, 0), 0u) << e.what();
    }
}

INSTANTIATE_TEST_SUITE_P(Files, Corpus, testing::ValuesIn(test::corpus_files()),
                         [](const auto& info) { return test::corpus_test_name(info.param); });

TEST(CorpusFolder, HasHostileFilesForEveryFormat) {
    const auto files = test::corpus_files();
    EXPECT_GE(files.size(), 60u);
    for (const Format& f : formats()) {
        const std::string prefix = std::string(f.name) + "/";
        const auto n = std::count_if(files.begin(), files.end(),
                                     [&](const std::string& p) { return p.rfind(prefix, 0) == 0; });
        EXPECT_GE(n, 8) << "tests/corpus/" << f.name << " has too few files";
    }
    // Folders are format names, so fuzz/run.sh seeds each reader with its own files.
    std::set<std::string> names;
    for (const Format& f : formats()) names.emplace(f.name);
    for (const auto& p : files) EXPECT_TRUE(names.count(p.substr(0, p.find('/')))) << p;
}

TEST(CorpusFolder, HoldsTheGeneratedBrokenFiles) {
    for (const auto& broken : test::broken_files()) {
        SCOPED_TRACE(broken.name);
        const auto path = test::corpus_dir() / broken.name;
        ASSERT_TRUE(std::filesystem::exists(path));
        EXPECT_EQ(test::read_bytes(path), broken.bytes);
    }
}

}  // namespace
}  // namespace hdrtone
