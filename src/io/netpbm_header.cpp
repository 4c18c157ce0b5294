// SPDX-License-Identifier: MIT
// The netpbm header: magic, size, colour resolution, and #MAX= in the comments.

#include <array>
#include <atomic>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hdrtone/parallel.hpp"
#include "io/decimal.hpp"
#include "io/formats.hpp"
#include "io/input.hpp"
#include "io/netpbm.hpp"

namespace hdrtone::io::netpbm {

namespace {

// Walks the header: tokens separated by whitespace, comments anywhere between and right after
// tokens. Collects #MAX= from the comments.
class HeaderParser {
public:
    HeaderParser(const Input& in, Header& header) : in_(in), h_(header) {}

    void skip_space_and_comments() {
        const auto* d = in_.data();
        while (pos_ < in_.size()) {
            if (is_space(d[pos_])) {
                ++pos_;
            } else if (d[pos_] == '#') {
                std::size_t start = pos_;
                while (pos_ < in_.size() && d[pos_] != '\n' && d[pos_] != '\r') ++pos_;
                comment(start, std::string_view(reinterpret_cast<const char*>(d) + start + 1,
                                                pos_ - start - 1));
            } else {
                return;
            }
        }
    }

    // Reads the next unsigned integer token. `what` names it in errors.
    std::uint64_t number(const char* what, std::uint64_t max_allowed) {
        skip_space_and_comments();
        const auto* d = in_.data();
        std::size_t start = pos_;
        while (pos_ < in_.size() && !is_space(d[pos_]) && d[pos_] != '#') ++pos_;
        std::string_view token(reinterpret_cast<const char*>(d) + start, pos_ - start);
        if (token.empty()) in_.fail_text(start, std::string("expected ") + what + ", got end of file");
        std::uint64_t value = 0;
        auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (ec == std::errc::result_out_of_range ||
            (ec == std::errc() && end == token.data() + token.size() && value > max_allowed)) {
            in_.fail_text(start, std::string(what) + " " + quote(token) + " is too large (at most " +
                                     std::to_string(max_allowed) + ")");
        }
        if (ec != std::errc() || end != token.data() + token.size()) {
            in_.fail_text(start, std::string("expected ") + what + " (a non-negative integer), got " +
                                     quote(token));
        }
        last_token_ = start;
        return value;
    }

    std::size_t pos() const { return pos_; }
    void set_pos(std::size_t p) { pos_ = p; }
    std::size_t last_token() const { return last_token_; }

private:
    void comment(std::size_t offset, std::string_view text) {
        std::size_t i = 0;
        while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
        text.remove_prefix(i);
        if (text.substr(0, 4) != "MAX=") return;
        std::string_view value = text.substr(4);
        while (!value.empty() && is_space(static_cast<unsigned char>(value.back())))
            value.remove_suffix(1);
        if (h_.max) in_.fail_text(offset, "a second #MAX comment " + quote(text));
        double m = 0;
        auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), m);
        if (ec != std::errc() || end != value.data() + value.size() || !std::isfinite(m) ||
            !(m > 0)) {
            in_.fail_text(offset, "expected #MAX=<a finite positive number>, got " +
                                      quote(std::string("#") + std::string(text)));
        }
        h_.max = m;
        h_.max_text = std::string(value);
    }

    const Input& in_;
    Header& h_;
    std::size_t pos_ = 2;
    std::size_t last_token_ = 0;
};

}  // namespace

Header parse_header(const Input& in) {
    Header h;
    const auto* d = in.data();
    if (in.size() < 2 || d[0] != 'P' || d[1] < '1' || d[1] > '6') {
        std::string_view head(reinterpret_cast<const char*>(d), std::min<std::size_t>(in.size(), 2));
        in.fail_text(0, "expected a netpbm magic number P1-P6, got " + quote(head));
    }
    h.kind = static_cast<char>(d[1]);
    HeaderParser p(in, h);
    if (in.size() > 2 && !is_space(d[2]) && d[2] != '#')
        in.fail_text(2, "expected whitespace after the magic number P" + std::string(1, h.kind));
    constexpr std::uint64_t int_max = 0x7fffffff;
    h.width = p.number("width", int_max);
    std::size_t size_at = p.last_token();
    h.height = p.number("height", int_max);
    in.check_size(h.width, h.height, size_at, true);
    const bool bitmap = h.kind == '1' || h.kind == '4';
    if (!bitmap) {
        const bool binary = h.kind == '5' || h.kind == '6';
        const std::uint64_t limit = binary ? 65535 : std::uint64_t(std::numeric_limits<std::int64_t>::max());
        h.maxval = p.number("colour resolution", limit);
        if (h.maxval == 0) in.fail_text(p.last_token(), "colour resolution must be at least 1, got 0");
    }
    // After the last header token exactly one whitespace byte precedes the raster (netpbm);
    // plain formats allow more whitespace, but no comment any more.
    std::size_t after = p.pos();
    if (bitmap) {
        // P1/P4: comments may still follow the height.
        if (h.kind == '1') {
            p.skip_space_and_comments();
            after = p.pos();
        } else {
            // one whitespace byte, comments allowed before it as in the header.
            p.set_pos(after);
            if (after < in.size() && d[after] == '#') {
                p.skip_space_and_comments();
                after = p.pos();
            } else if (after < in.size()) {
                ++after;
            }
        }
        h.raster = after;
        return h;
    }
    if (after < in.size() && d[after] == '#')
        in.fail_text(after, "a comment after the colour resolution, where the raster begins");
    if (after >= in.size()) in.fail_text(after, "expected the raster after the colour resolution, got end of file");
    h.raster = after + 1;
    return h;
}

// Samples [first, last) of a plain raster from clean text (decimal.hpp), each stored
// `copies` times: v = s * scale in double, as a float.

std::string_view variant_name(char kind) {
    switch (kind) {
        case '1': return "P1 (plain bitmap)";
        case '2': return "P2 (plain greyscale)";
        case '3': return "P3 (plain RGB)";
        case '4': return "P4 (binary bitmap)";
        case '5': return "P5 (binary greyscale)";
        default: return "P6 (binary RGB)";
    }
}

void describe(const Header& h, LoadedImage& result) {
    result.info.format = "ppm";
    // Without #MAX, an ordinary netpbm file holds display code values (LDR).
    result.info.ldr = !h.max && h.maxval <= 65535;
    auto& f = result.info.fields;
    f.emplace_back("variant", variant_name(h.kind));
    f.emplace_back("width", std::to_string(h.width));
    f.emplace_back("height", std::to_string(h.height));
    if (h.kind != '1' && h.kind != '4') f.emplace_back("colour resolution", std::to_string(h.maxval));
    f.emplace_back("MAX", h.max ? h.max_text : std::string("absent (1)"));
}

}  // namespace hdrtone::io::netpbm
