// SPDX-License-Identifier: MIT
// The hostile OpenEXR files of tests/corpus/exr (made by tests/support/make_exr_corpus.py),
// through io::read_exr: each is refused with one hdrtone::Error naming the file and a byte,
// the same message at 1 and 3 threads; anything else thrown (or a crash) is a bug.

#include <gtest/gtest.h>

#include <random>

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

namespace hdrtone {
namespace {

// Random byte edits of valid files (every writable compression, and a tiled ZIP file): each
// read either succeeds or throws hdrtone::Error; anything else, or a crash, fails.
void mutate_and_read(const std::vector<unsigned char>& original, int rounds, unsigned seed) {
    std::mt19937 rng(seed);
    int errors = 0;
    for (int r = 0; r < rounds; ++r) {
        std::vector<unsigned char> b = original;
        const int edits = 1 + static_cast<int>(rng() % 4);
        for (int e = 0; e < edits; ++e) {
            // Mostly the header and offset table (the first 1 KiB), sometimes anywhere.
            const std::size_t span = rng() % 2 ? std::min<std::size_t>(b.size(), 1024) : b.size();
            b[rng() % span] = static_cast<unsigned char>(rng());
        }
        if (rng() % 8 == 0) b.resize(rng() % b.size());
        try {
            io::read_exr(b, "mutated.exr", {});
        } catch (const Error& e) {
            ++errors;
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
        }
    }
    EXPECT_GT(errors, 0);
}

TEST(ExrMutations, NeverCrash) {
    Image img(61, 37);
    for (int y = 0; y < 37; ++y)
        for (int x = 0; x < 61; ++x)
            for (int c = 0; c < 3; ++c) img.at(x, y)[c] = 0.01f * static_cast<float>(x * (c + 1) + y);
    unsigned seed = 1;
    for (int c = 0; c < 4; ++c)
        for (auto t : {ExrWriteOptions::PixelType::half, ExrWriteOptions::PixelType::float32})
            mutate_and_read(test::exr_bytes(img, {.compression = static_cast<ExrWriteOptions::Compression>(c), .type = t}), 400, seed++);
    const std::string tiled = test::read_bytes(test::data_file("exr/KernerEnvLatLong.exr"));
    mutate_and_read(std::vector<unsigned char>(tiled.begin(), tiled.end()), 60, 99);
}

}  // namespace
}  // namespace hdrtone
