// SPDX-License-Identifier: MIT
#pragma once
// Errors thrown by the library. Library code never exits; tools turn these into exit statuses.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hdrtone {

// A file name as messages print it: as it is when it holds no control character (bytes below
// 0x20, and 0x7f), else in double quotes with C escapes (\n, \t, \r, \", \\, \xHH), so that a
// name cannot split a one-line message or send escape sequences to the terminal:
//   "a\nb.ppm": cannot open: no such file
std::string quote_name(std::string_view name);

// Where in a file a problem was found. line == 0 means "not a text position" (binary formats).
struct FilePosition {
    std::uint64_t byte = 0;
    std::uint64_t line = 0;
};

// A file could not be read or written: carries the path, the position when known, and a message
// saying what was expected and what was found. what() is the full one-line message, e.g.
//   atrium.ppm:4 (byte 37): expected colour resolution, got "abc"
class Error : public std::runtime_error {
public:
    Error(std::string path, std::string message);
    Error(std::string path, FilePosition position, std::string message);

    const std::string& path() const { return path_; }
    const std::string& message() const { return message_; }
    bool has_position() const { return has_position_; }
    FilePosition position() const { return position_; }

private:
    std::string path_;
    std::string message_;
    FilePosition position_;
    bool has_position_ = false;
};

// A bad command line or parameter value (exit status 2 in the tools).
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace hdrtone
