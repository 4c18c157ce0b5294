// SPDX-License-Identifier: MIT
#include "cli/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace hdrtone::cli {

namespace {

std::string duration_text(double seconds) {
    const long s = std::lround(seconds);
    char buf[32];
    if (s >= 3600)
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
    else
        std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
    return buf;
}

}  // namespace

Progress::Mode Progress::choose(bool progress, bool quiet) {
    if (quiet) return Mode::quiet;
    if (progress || ::isatty(STDERR_FILENO)) return Mode::bar;
    return Mode::plain;
}

Progress::Progress(std::string_view program, std::size_t files, Mode mode)
    : program_(program), files_(files), mode_(mode), start_(std::chrono::steady_clock::now()) {
    std::lock_guard lock(mutex_);
    draw_locked();
}

Progress::~Progress() {
    std::lock_guard lock(mutex_);
    if (drawn_ > 0) std::cerr << '\n' << std::flush;
}

std::string Progress::line(std::size_t done, std::size_t files, std::uint64_t pixels,
                           double seconds) {
    std::string text = std::to_string(done) + "/" + std::to_string(files) + " files";
    if (done > 0 && seconds > 0) {
        char rate[32];
        std::snprintf(rate, sizeof rate, ", %.1f Mpx/s",
                      static_cast<double>(pixels) / seconds / 1e6);
        text += rate;
        // From the files' average so far: the pixel counts of the files still to come are unknown
        // until they are read.
        text +=
            ", " +
            duration_text(seconds / static_cast<double>(done) * static_cast<double>(files - done)) +
            " left";
    }
    return text;
}

void Progress::draw_locked() {
    if (mode_ != Mode::bar) return;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::string text = program_ + ": " + line(done_, files_, pixels_, seconds);
    // Padded over the previous, longer text instead of an ANSI erase, which a pipe would keep.
    std::cerr << '\r' << text << std::string(drawn_ > text.size() ? drawn_ - text.size() : 0, ' ')
              << std::flush;
    drawn_ = text.size();
}

void Progress::file_done(std::uint64_t pixels) {
    std::lock_guard lock(mutex_);
    ++done_;
    pixels_ += pixels;
    draw_locked();
}

void Progress::message(std::string_view text) {
    std::lock_guard lock(mutex_);
    if (mode_ == Mode::quiet) return;
    if (drawn_ > 0) std::cerr << '\r' << std::string(drawn_, ' ') << '\r';
    std::cerr << text << '\n';
    drawn_ = 0;
    draw_locked();
}

}  // namespace hdrtone::cli
