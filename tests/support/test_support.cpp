// SPDX-License-Identifier: MIT
#include "support/test_support.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace hdrtone::test {

std::filesystem::path data_dir() {
    if (const char* env = std::getenv("HDRTONE_DATA"); env && *env) return env;
    return HDRTONE_DEFAULT_DATA;
}

std::filesystem::path data_file(const std::string& relative) {
    auto p = data_dir() / relative;
    if (!std::filesystem::exists(p)) {
        ADD_FAILURE() << "real test image missing: " << p
                      << " (set HDRTONE_DATA to the folder with hdr/, pfm/, ppm/)";
        throw std::runtime_error("missing test data " + p.string());
    }
    return p;
}

TempDir::TempDir() {
    std::random_device rd;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "hdrtone";
    for (char& c : name)
        if (c == '/') c = '_';
    path_ = std::filesystem::temp_directory_path() / ("hdrtone-test-" + name + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
}

std::filesystem::path bin_dir() { return HDRTONE_BIN_DIR; }

namespace {

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

}  // namespace

RunResult run_tool(const std::string& tool, const std::vector<std::string>& args,
                   const std::string& stdin_file) {
    TempDir tmp;
    std::string cmd = shell_quote((bin_dir() / tool).string());
    for (const auto& a : args) cmd += " " + shell_quote(a);
    cmd += " >" + shell_quote((tmp / "out").string()) + " 2>" + shell_quote((tmp / "err").string());
    cmd += " <" + shell_quote(stdin_file.empty() ? "/dev/null" : stdin_file);
    int raw = std::system(cmd.c_str());
    RunResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    r.out = read_bytes(tmp / "out");
    r.err = read_bytes(tmp / "err");
    return r;
}

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream f(path, std::ios::binary);
    f << bytes;
}

std::string read_bytes(const std::filesystem::path& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

}  // namespace hdrtone::test
