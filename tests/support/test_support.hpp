// SPDX-License-Identifier: MIT
#pragma once
// Test helpers: the real-image folder, temporary folders, running the tools.

#include <filesystem>
#include <string>
#include <vector>

#include "hdrtone/image.hpp"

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

// The mean of each factor x factor block (a box filter), dropping the last partial blocks: small
// real images for the tests' direct (slow) implementations of the operators.
Image downscale(const Image& image, int factor);

// The reference solution of the discrete Poisson equation lap(u) = rhs on a w x h grid with the
// Neumann boundary (the 5-point Laplacian, no flux across the border), by plain conjugate
// gradients in double on -lap(u) = -rhs until |r|^2 <= stop |r0|^2; rhs must sum to 0. Returns
// the zero-mean solution.
std::vector<double> neumann_poisson_cg(const std::vector<double>& rhs, int w, int h, double stop, int max_iterations);

}  // namespace hdrtone::test
