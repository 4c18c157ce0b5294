// SPDX-License-Identifier: MIT
// The hostile OpenEXR files of tests/corpus/exr (made by tests/support/make_exr_corpus.py),
// through io::read_exr: each is refused with one hdrtone::Error naming the file and a byte,
// the same message at 1 and 3 threads; anything else thrown (or a crash) is a bug.

#include <gtest/gtest.h>

#include "exr_support.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"
#include "support/corpus.hpp"

namespace hdrtone {
namespace {

std::vector<std::string> exr_corpus() {
    std::vector<std::string> files;
    for (const auto& f : test::corpus_files())
        if (f.rfind("exr/", 0) == 0) files.push_back(f);
    return files;
}

class ExrCorpus : public testing::TestWithParam<std::string> {};

TEST_P(ExrCorpus, IsRefusedWithOneLineErrorNamingFileAndByte) {
    const std::string name = GetParam();
    const std::string bytes = test::read_bytes(test::corpus_dir() / name);
    const std::span<const unsigned char> span(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
    std::string first;
    for (int threads : {1, 3}) {
        set_thread_limit(threads);
        try {
            io::read_exr(span, name, {});
            ADD_FAILURE() << "decoded without an error";
        } catch (const Error& e) {
            EXPECT_EQ(e.path(), name);
            EXPECT_TRUE(e.has_position()) << e.what();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
            if (first.empty()) first = e.what();
            EXPECT_EQ(first, e.what());
        }
    }
    set_thread_limit(0);
    RecordProperty("message", first);
    std::cout << "  " << first << "\n";
}

INSTANTIATE_TEST_SUITE_P(Files, ExrCorpus, testing::ValuesIn(exr_corpus()),
                         [](const auto& info) { return test::corpus_test_name(info.param); });

TEST(ExrCorpusFolder, HasEnoughFiles) { EXPECT_GE(exr_corpus().size(), 12u); }

}  // namespace
}  // namespace hdrtone
