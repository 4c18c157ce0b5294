// SPDX-License-Identifier: MIT
#pragma once
// The progress line of a batch on stderr: files done, pixels per second, time left, redrawn in
// place with \r. Thread-safe; while it is shown, warnings go through message() so that they
// print on lines of their own and the bar is drawn again below them.

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>

namespace hdrtone::cli {

class Progress {
  public:
    enum class Mode { plain, bar, quiet };  // plain: messages only; quiet: nothing but errors

    // --progress forces the bar, --quiet removes it and the messages; otherwise the bar is
    // drawn when stderr is a terminal.
    static Mode choose(bool progress, bool quiet);

    Progress(std::string_view program, std::size_t files, Mode mode);
    ~Progress();  // ends the bar's line
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    void file_done(std::uint64_t pixels);
    // One diagnostic (without its newline); dropped in quiet mode.
    void message(std::string_view text);
    // "3/10 files, 12.4 Mpx/s, 0:07 left": the bar's text for these counts (seconds elapsed).
    static std::string line(std::size_t done, std::size_t files, std::uint64_t pixels,
                            double seconds);

  private:
    void draw_locked();

    std::mutex mutex_;
    std::string program_;
    std::size_t files_ = 0;
    std::size_t done_ = 0;
    std::uint64_t pixels_ = 0;
    Mode mode_;
    std::chrono::steady_clock::time_point start_;
    std::size_t drawn_ = 0;  // length of the bar on screen, 0 when none
};

}  // namespace hdrtone::cli
