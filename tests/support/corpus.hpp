// SPDX-License-Identifier: MIT
#pragma once
// The corpus of hostile files committed under tests/corpus/<format>/<what-it-breaks>.<ext>:
// every file there must be refused with a one-line error naming the file and the place.
// The tests iterate the folder, so adding a file adds a test (and a fuzzing seed).

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

namespace hdrtone::test {

inline std::filesystem::path corpus_dir() {
    return std::filesystem::path(HDRTONE_SOURCE_DIR) / "tests" / "corpus";
}

// The inputs that once crashed a fuzzer: tests/fuzz/regressions/<target>/<what-it-broke>.
inline std::filesystem::path fuzz_regressions_dir() {
    return std::filesystem::path(HDRTONE_SOURCE_DIR) / "tests" / "fuzz" / "regressions";
}

// The files below `dir` as paths relative to it, e.g. "rgbe/truncated-rle.hdr", sorted.
inline std::vector<std::string> corpus_files(const std::filesystem::path& dir = corpus_dir()) {
    std::vector<std::string> files;
    std::error_code ec;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir, ec))
        if (e.is_regular_file()) files.push_back(std::filesystem::relative(e.path(), dir).string());
    std::sort(files.begin(), files.end());
    return files;
}

// A test name for gtest: letters, digits and '_'.
inline std::string corpus_test_name(const std::string& relative) {
    std::string name = relative;
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

}  // namespace hdrtone::test
