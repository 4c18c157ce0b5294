// SPDX-License-Identifier: MIT
// Portable Float Map (Paul Debevec's HDRShop format, as netpbm's pfm documents it):
//   "PF" (RGB) or "Pf" (greyscale), whitespace, width, whitespace, height, whitespace, a scale
//   whose sign gives the byte order (negative: little-endian) and whose magnitude is kept as
//   metadata, one whitespace byte, then 32-bit IEEE floats, rows from the bottom to the top.
// Floats are moved bit for bit (std::bit_cast), so round trips keep every value, negative
// zero, infinities and NaN payloads included.

#include <bit>
#include <charconv>
#include <cmath>
#include <string>

#include "hdrtone/parallel.hpp"
#include "io/bytes.hpp"
#include "io/formats.hpp"
#include "io/input.hpp"

namespace hdrtone::io {

namespace {

constexpr bool is_space(unsigned char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// A small cursor over the text header.
class HeaderCursor {
public:
    explicit HeaderCursor(const Input& in) : in_(in) {}

    // The next whitespace-separated token; `what` names it in errors.
    std::string_view token(const char* what) {
        const auto* d = in_.data();
        if (pos_ < in_.size() && !is_space(d[pos_]))
            in_.fail_text(pos_, std::string("expected whitespace before the ") + what);
        while (pos_ < in_.size() && is_space(d[pos_])) ++pos_;
        start_ = pos_;
        while (pos_ < in_.size() && !is_space(d[pos_])) ++pos_;
        if (start_ == pos_) in_.fail_text(start_, std::string("expected the ") + what + ", got end of file");
        return {reinterpret_cast<const char*>(d) + start_, pos_ - start_};
    }

    std::uint64_t size(const char* what) {
        std::string_view t = token(what);
        std::uint64_t v = 0;
        auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec == std::errc::result_out_of_range) {
            in_.fail_text(start_, std::string(what) + " " + quote(t) + " is too large");
        }
        if (ec != std::errc() || p != t.data() + t.size()) {
            in_.fail_text(start_, std::string("expected the ") + what + " (a positive integer), got " +
                                      quote(t));
        }
        return v;
    }

    std::size_t pos() const { return pos_; }
    std::size_t start() const { return start_; }

private:
    const Input& in_;
    std::size_t pos_ = 2;
    std::size_t start_ = 0;
};

std::string number_text(double v) {
    char buf[32];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, end);
}

}  // namespace

bool sniff_pfm(std::span<const unsigned char> head) {
    return head.size() >= 3 && head[0] == 'P' && (head[1] == 'F' || head[1] == 'f') && is_space(head[2]);
}

LoadedImage read_pfm(std::span<const unsigned char> bytes, const std::string& path,
                     const ReadOptions& options) {
    Input in(bytes, path, options);
    // The table's reader may be called without the sniffer (fuzz/read_fuzzer --format=pfm).
    if (!sniff_pfm(bytes.first(std::min<std::size_t>(bytes.size(), 3))))
        in.fail_text(0, "expected the PFM magic number PF or Pf and whitespace");
    const bool grey = in.data()[1] == 'f';
    HeaderCursor cursor(in);
    const std::uint64_t width = cursor.size("width");
    const std::size_t size_at = cursor.start();
    const std::uint64_t height = cursor.size("height");
    in.check_size(width, height, size_at, true);
    const std::string_view scale_text = cursor.token("scale");
    double scale = 0;
    auto [p, ec] = std::from_chars(scale_text.data(), scale_text.data() + scale_text.size(), scale);
    if (ec != std::errc() || p != scale_text.data() + scale_text.size() || !std::isfinite(scale) ||
        scale == 0.0) {
        in.fail_text(cursor.start(), "expected the scale (a non-zero number whose sign gives the byte "
                                     "order), got " + quote(scale_text));
    }
    // Exactly one whitespace byte ends the header (the raster may begin with any byte).
    if (cursor.pos() >= in.size()) in.fail_text(cursor.pos(), "expected the raster after the scale, got end of file");
    const std::size_t raster = cursor.pos() + 1;
    const bool little = scale < 0;

    const std::uint64_t channels = grey ? 1 : 3;
    const std::uint64_t row_bytes = width * channels * 4;
    const std::uint64_t needed = row_bytes * height;  // no overflow: width * height <= max_pixels
    const std::uint64_t have = in.size() - std::min(raster, in.size());
    if (have < needed) {
        in.fail_binary(in.size(), "truncated raster: " + std::to_string(width) + "x" +
                                      std::to_string(height) + (grey ? " grey" : " RGB") + " needs " +
                                      std::to_string(needed) + " bytes, found " + std::to_string(have));
    }

    LoadedImage result;
    if (have > needed) {
        result.warnings.push_back(path + ": " + std::to_string(have - needed) +
                                  " bytes after the raster ignored");
    }
    result.image = Image(static_cast<int>(width), static_cast<int>(height));
    Image& img = result.image;
    const int w = img.width(), h = img.height();
    const unsigned char* base = in.data() + raster;
    parallel_for_rows(h, w, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const unsigned char* src = base + row_bytes * static_cast<std::uint64_t>(h - 1 - y);
            float* dst = img.row(y).data();
            for (int x = 0; x < w; ++x) {
                for (std::uint64_t k = 0; k < channels; ++k) {
                    const unsigned char* b = src + 4 * (x * channels + k);
                    const float v = std::bit_cast<float>(little ? load_le32(b) : load_be32(b));
                    if (grey) {
                        dst[3 * x] = dst[3 * x + 1] = dst[3 * x + 2] = v;
                    } else {
                        dst[3 * x + k] = v;
                    }
                }
            }
        }
    });

    result.info.format = "pfm";
    result.info.pfm_scale = std::fabs(scale);
    auto& f = result.info.fields;
    f.emplace_back("variant", grey ? "Pf (greyscale)" : "PF (RGB)");
    f.emplace_back("scale", number_text(std::fabs(scale)) + " (as written: " + std::string(scale_text) + ")");
    f.emplace_back("byte order", little ? "little-endian" : "big-endian");
    return result;
}

WriteReport write_pfm(const Image& image, const WriteOptions&, ByteSink& out) {
    const int w = image.width(), h = image.height();
    const std::string header = "PF\n" + std::to_string(w) + " " + std::to_string(h) + "\n-1\n";
    out.write({reinterpret_cast<const unsigned char*>(header.data()), header.size()});
    // Rows bottom to top: write row h - 1 - y at position y.
    std::string row;
    row.reserve(12 * static_cast<std::size_t>(w));
    for (int y = h - 1; y >= 0; --y) {
        row.clear();
        for (float v : image.row(y)) append_le32(row, std::bit_cast<std::uint32_t>(v));
        out.write({reinterpret_cast<const unsigned char*>(row.data()), row.size()});
    }
    return {};
}

}  // namespace hdrtone::io
