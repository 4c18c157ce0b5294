// SPDX-License-Identifier: MIT
#include "hdrtone/error.hpp"

#include <utility>

namespace hdrtone {

namespace {

std::string compose(const std::string& path, const FilePosition* position,
                    const std::string& message) {
    std::string text = path;
    if (position) {
        if (position->line > 0) text.append(":").append(std::to_string(position->line));
        text.append(" (byte ").append(std::to_string(position->byte)).append(")");
    }
    return text.append(": ").append(message);
}

}  // namespace

Error::Error(std::string path, std::string message)
    : std::runtime_error(compose(path, nullptr, message)),
      path_(std::move(path)),
      message_(std::move(message)) {}

Error::Error(std::string path, FilePosition position, std::string message)
    : std::runtime_error(compose(path, &position, message)),
      path_(std::move(path)),
      message_(std::move(message)),
      position_(position),
      has_position_(true) {}

}  // namespace hdrtone
