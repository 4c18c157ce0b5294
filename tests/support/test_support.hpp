// SPDX-License-Identifier: MIT
#pragma once
// Test helpers: the real-image folder, temporary folders, running the tools.

#include <filesystem>
#include <string>
#include <vector>

namespace hdrtone::test {

// ../shared/data (or $HDRTONE_DATA). Tests that use it fail loudly when it is missing.
std::filesystem::path data_dir();
// A path to a real image; fails the test (and throws) when the file is missing.
std::filesystem::path data_file(const std::string& relative);

// A fresh, empty folder for one test, removed when the object is destroyed.
class TempDir {
public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

std::filesystem::path bin_dir();

struct RunResult {
    int status = -1;  // exit status
    std::string out, err;
};
// Runs build/bin/<tool> with args (no shell quoting issues: args are quoted here).
RunResult run_tool(const std::string& tool, const std::vector<std::string>& args,
                   const std::string& stdin_file = "");

void write_bytes(const std::filesystem::path& path, const std::string& bytes);
std::string read_bytes(const std::filesystem::path& path);

}  // namespace hdrtone::test
