// SPDX-License-Identifier: MIT
#include "hdrtone/error.hpp"

#include <algorithm>
#include <utility>

namespace hdrtone {

namespace {

std::string compose(const std::string& path, const FilePosition* position,
                    const std::string& message) {
    std::string text = quote_name(path);
    if (position) {
        if (position->line > 0) text.append(":").append(std::to_string(position->line));
        text.append(" (byte ").append(std::to_string(position->byte)).append(")");
    }
    return text.append(": ").append(message);
}

}  // namespace

std::string quote_name(std::string_view name) {
    auto is_control = [](unsigned char c) { return c < 0x20 || c == 0x7f; };
    if (std::none_of(name.begin(), name.end(), is_control)) return std::string(name);
    std::string text = "\"";
    for (unsigned char c : name) {
        switch (c) {
            case '\n': text += "\\n"; break;
            case '\t': text += "\\t"; break;
            case '\r': text += "\\r"; break;
            case '"': text += "\\\""; break;
            case '\\': text += "\\\\"; break;
            default:
                if (is_control(c)) {
                    static constexpr char hex[] = "0123456789abcdef";
                    text += "\\x";
                    text += hex[c >> 4];
                    text += hex[c & 15];
                } else {
                    text += static_cast<char>(c);
                }
        }
    }
    return text += '"';
}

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
