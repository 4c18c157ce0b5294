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

// Paths relative to corpus_dir(), e.g. "rgbe/truncated-rle.hdr", sorted.
inline std::vector<std::string> corpus_files() {
    std::vector<std::string> files;
    std::error_code ec;
    for (const auto& e : std::filesystem::recursive_directory_iterator(corpus_dir(), ec))
        if (e.is_regular_file()) files.push_back(std::filesystem::relative(e.path(), corpus_dir()).string());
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
