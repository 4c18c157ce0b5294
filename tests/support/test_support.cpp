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

Image downscale(const Image& image, int factor) {
    Image out(image.width() / factor, image.height() / factor);
    for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x)
            for (int c = 0; c < 3; ++c) {
                double s = 0;
                for (int j = 0; j < factor; ++j)
                    for (int i = 0; i < factor; ++i) s += image.at(x * factor + i, y * factor + j)[c];
                out.at(x, y)[c] = static_cast<float>(s / (factor * factor));
            }
    return out;
}

std::vector<double> neumann_poisson_cg(const std::vector<double>& rhs, int w, int h, double stop, int max_iterations) {
    const std::size_t n = rhs.size();
    auto neg_lap = [&](const std::vector<double>& u) {
        std::vector<double> out(n);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * w + x;
                double s = 0;
                if (x > 0) s += u[i] - u[i - 1];
                if (x + 1 < w) s += u[i] - u[i + 1];
                if (y > 0) s += u[i] - u[i - w];
                if (y + 1 < h) s += u[i] - u[i + w];
                out[i] = s;
            }
        return out;
    };
    std::vector<double> u(n, 0.0), r(n);
    for (std::size_t i = 0; i < n; ++i) r[i] = -rhs[i];
    std::vector<double> p = r;
    double rr = 0;
    for (double v : r) rr += v * v;
    const double limit = rr * stop;
    for (int it = 0; it < max_iterations && rr > limit; ++it) {
        const std::vector<double> ap = neg_lap(p);
        double pap = 0;
        for (std::size_t i = 0; i < n; ++i) pap += p[i] * ap[i];
        const double a = rr / pap;
        double rr2 = 0;
        for (std::size_t i = 0; i < n; ++i) {
            u[i] += a * p[i];
            r[i] -= a * ap[i];
            rr2 += r[i] * r[i];
        }
        for (std::size_t i = 0; i < n; ++i) p[i] = r[i] + rr2 / rr * p[i];
        rr = rr2;
    }
    double mean = 0;
    for (double v : u) mean += v;
    mean /= static_cast<double>(n);
    for (double& v : u) v -= mean;
    return u;
}

}  // namespace hdrtone::test
