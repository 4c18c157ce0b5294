// SPDX-License-Identifier: MIT
// PNG reader: every colour type and bit depth of PNG spec section 11.2.2, all five filters,
// Adam7 or not. Values load linearly as stored code / (2^depth - 1) (palette entries / 255);
// alpha is dropped. Every chunk's length and CRC is checked, unknown critical chunks are
// rejected, and the image size is checked before anything is allocated or inflated.

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "io/checksum.hpp"
#include "io/deflate.hpp"
#include "io/formats.hpp"
#include "io/input.hpp"
#include "io/png.hpp"

namespace hdrtone::io {

namespace {

// DEFLATE's densest output: a 258-byte match in 2 bits (one-bit length and distance codes),
// so n compressed bytes inflate to at most 1032 n (plus the few bytes of a block's end).
constexpr std::uint64_t max_inflate_ratio = 1032;

std::uint32_t be32(const unsigned char* p) {
    return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}

std::string hex32(std::uint32_t v) {
    static const char digits[] = "0123456789abcdef";
    std::string s = "0x";
    for (int k = 7; k >= 0; --k) s += digits[(v >> (4 * k)) & 15];
    return s;
}

struct Header {
    std::uint32_t width = 0, height = 0;
    int depth = 0, colour = 0, interlace = 0;
};

// A piece of the zlib stream: where IDAT data starts in the concatenated stream and in the file.
struct Segment {
    std::size_t stream_offset, file_offset, length;
};

class Reader {
  public:
    explicit Reader(const Input& in) : in_(in) {}

    LoadedImage read() {
        if (in_.size() < 8 || !std::equal(png::signature.begin(), png::signature.end(), in_.data()))
            in_.fail_binary(0, "not a PNG file: the 8-byte signature is missing");
        read_chunks();
        std::vector<unsigned char> raw = inflate();
        LoadedImage out;
        out.image = Image(static_cast<int>(h_.width), static_cast<int>(h_.height));
        for (int p = 0; p < (h_.interlace ? 7 : 1); ++p) {
            const png::Pass pass = h_.interlace ? png::adam7[p] : png::Pass{0, 0, 1, 1};
            decode_pass(raw, pass, p, [&](const unsigned char* row, std::uint64_t w, int x0, int dx, int y) {
                store_row(row, w, x0, dx, y, out.image);
            });
        }
        info(out);
        return out;
    }

    // The same file as 8-bit code values, for bit depth 8 (TMQI's input): no float image.
    // nullopt for other depths (the caller reads the image).
    std::optional<LdrCodes> read_codes() {
        if (in_.size() < 8 || !std::equal(png::signature.begin(), png::signature.end(), in_.data()))
            in_.fail_binary(0, "not a PNG file: the 8-byte signature is missing");
        read_chunks();
        if (h_.depth != 8) return std::nullopt;
        std::vector<unsigned char> raw = inflate();
        LdrCodes out;
        out.width = static_cast<int>(h_.width);
        out.height = static_cast<int>(h_.height);
        out.rgb.resize(3 * static_cast<std::size_t>(h_.width) * h_.height);
        std::array<std::array<std::uint8_t, 3>, 256> palette{};
        for (std::size_t i = 0; i < palette_.size(); ++i)
            for (int c = 0; c < 3; ++c)
                palette[i][c] = static_cast<std::uint8_t>(std::lround(palette_[i][c] * 255.0f));
        const int spp = png::samples_per_pixel(h_.colour);
        for (int p = 0; p < (h_.interlace ? 7 : 1); ++p) {
            const png::Pass pass = h_.interlace ? png::adam7[p] : png::Pass{0, 0, 1, 1};
            decode_pass(raw, pass, p, [&](const unsigned char* row, std::uint64_t w, int x0, int dx, int y) {
                std::uint8_t* line = out.rgb.data() + 3 * static_cast<std::size_t>(y) * h_.width;
                for (std::uint64_t i = 0; i < w; ++i) {
                    std::uint8_t* px = line + 3 * (static_cast<std::size_t>(x0) + static_cast<std::size_t>(i) * dx);
                    const unsigned char* sample = row + static_cast<std::size_t>(i) * spp;
                    if (h_.colour == png::palette) {
                        if (*sample >= palette_.size()) bad_index(x0 + static_cast<int>(i) * dx, y, *sample);
                        std::copy(palette[*sample].begin(), palette[*sample].end(), px);
                    } else if (spp >= 3) {
                        px[0] = sample[0], px[1] = sample[1], px[2] = sample[2];
                    } else {
                        px[0] = px[1] = px[2] = sample[0];
                    }
                }
            });
        }
        LoadedImage described;
        info(described);
        out.info = std::move(described.info);
        out.warnings = std::move(described.warnings);
        return out;
    }

  private:
    // Section 5.3 and 5.6: chunks, their order and their CRCs, up to IEND.
    void read_chunks() {
        std::size_t pos = 8;
        bool idat_done = false;
        for (;;) {
            if (in_.size() - pos < 12) {
                if (pos == in_.size()) in_.fail_binary(pos, "file ends without an IEND chunk");
                in_.fail_binary(pos, "truncated chunk: " + std::to_string(in_.size() - pos) +
                                         " bytes left, a chunk takes at least 12");
            }
            const unsigned char* p = in_.data() + pos;
            const std::uint32_t length = be32(p);
            const std::string type(reinterpret_cast<const char*>(p + 4), 4);
            for (unsigned char c : type)
                if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z')))
                    in_.fail_binary(pos + 4,
                                    "chunk type " + quote(type) + " is not four ASCII letters");
            if (length > 0x7fffffffu)
                in_.fail_binary(pos, "chunk " + type + " length " + std::to_string(length) +
                                         " exceeds 2^31 - 1");
            if (length > in_.size() - pos - 12) {
                in_.fail_binary(pos, "chunk " + type + " of " + std::to_string(length) +
                                         " bytes runs past the end of the file (" +
                                         std::to_string(in_.size() - pos - 12) + " bytes left)");
            }
            const std::size_t data = pos + 8, crc_at = data + length;
            const std::uint32_t stored = be32(in_.data() + crc_at);
            const std::uint32_t computed =
                crc32(in_.bytes().subspan(pos + 4, 4 + std::size_t{length}));
            if (stored != computed)
                in_.fail_binary(crc_at, "chunk " + type + " CRC is " + hex32(stored) +
                                            ", computed " + hex32(computed));
            if (chunks_.empty() && type != "IHDR")
                in_.fail_binary(pos, "first chunk is " + type + ", expected IHDR");
            note_chunk(type);
            if (!idat_.empty() && type != "IDAT") idat_done = true;

            if (type == "IHDR") {
                if (h_.depth != 0) in_.fail_binary(pos, "second IHDR chunk");
                ihdr(data, length);
            } else if (type == "PLTE") {
                plte(pos, data, length);
            } else if (type == "IDAT") {
                if (idat_done) in_.fail_binary(pos, "IDAT chunks are not consecutive");
                if (h_.colour == png::palette && palette_.empty())
                    in_.fail_binary(pos, "palette image has no PLTE chunk before its IDAT");
                idat_.push_back({idat_total_, data, length});
                idat_total_ += length;
            } else if (type == "IEND") {
                if (length != 0)
                    in_.fail_binary(
                        pos, "IEND chunk has " + std::to_string(length) + " bytes, expected 0");
                end_ = pos;
                break;
            } else if (!(static_cast<unsigned char>(type[0]) & 0x20)) {
                // Section 5.4: bit 5 of the first byte clear means the chunk is critical.
                in_.fail_binary(pos + 4, "unknown critical chunk " + type);
            }
            pos = crc_at + 4;
        }
        if (idat_.empty()) in_.fail_binary(end_, "no IDAT chunk before IEND");
    }

    void note_chunk(const std::string& type) {
        if (!chunks_.empty() && chunks_.back().first == type) {
            ++chunks_.back().second;
        } else {
            chunks_.emplace_back(type, 1);
        }
    }

    // Section 11.2.2.
    void ihdr(std::size_t data, std::uint32_t length) {
        if (length != 13)
            in_.fail_binary(data - 8,
                            "IHDR chunk has " + std::to_string(length) + " bytes, expected 13");
        const unsigned char* p = in_.data() + data;
        h_.width = be32(p);
        h_.height = be32(p + 4);
        h_.depth = p[8];
        h_.colour = p[9];
        h_.interlace = p[12];
        if (h_.width == 0 || h_.height == 0 || h_.width > 0x7fffffffu || h_.height > 0x7fffffffu) {
            in_.fail_binary(data, "IHDR image size " + std::to_string(h_.width) + "x" +
                                      std::to_string(h_.height) +
                                      " is invalid (each must be 1 .. 2^31 - 1)");
        }
        const int d = h_.depth;
        bool ok_depth = false;
        switch (h_.colour) {
            case png::grey:
                ok_depth = d == 1 || d == 2 || d == 4 || d == 8 || d == 16;
                break;
            case png::palette:
                ok_depth = d == 1 || d == 2 || d == 4 || d == 8;
                break;
            case png::rgb:
            case png::grey_alpha:
            case png::rgba:
                ok_depth = d == 8 || d == 16;
                break;
            default:
                in_.fail_binary(data + 9, "IHDR colour type " + std::to_string(h_.colour) +
                                              " is not 0, 2, 3, 4 or 6");
        }
        if (!ok_depth) {
            in_.fail_binary(data + 8, "IHDR bit depth " + std::to_string(d) +
                                          " is not allowed for colour type " +
                                          std::to_string(h_.colour) + " (" +
                                          std::string(png::colour_type_name(h_.colour)) + ")");
        }
        if (p[10] != 0)
            in_.fail_binary(data + 10,
                            "IHDR compression method " + std::to_string(p[10]) + " is not 0");
        if (p[11] != 0)
            in_.fail_binary(data + 11, "IHDR filter method " + std::to_string(p[11]) + " is not 0");
        if (h_.interlace > 1)
            in_.fail_binary(data + 12, "IHDR interlace method " + std::to_string(h_.interlace) +
                                           " is not 0 or 1");
        in_.check_size(h_.width, h_.height, data, false);
    }

    // Section 11.2.3.
    void plte(std::size_t pos, std::size_t data, std::uint32_t length) {
        if (!palette_.empty()) in_.fail_binary(pos, "second PLTE chunk");
        if (!idat_.empty()) in_.fail_binary(pos, "PLTE chunk after IDAT");
        if (h_.colour == png::grey || h_.colour == png::grey_alpha)
            in_.fail_binary(pos, "PLTE chunk in a greyscale image");
        if (length == 0 || length % 3 != 0 || length > 768)
            in_.fail_binary(pos, "PLTE chunk has " + std::to_string(length) +
                                     " bytes, expected 3 to 768 in steps of 3");
        const std::size_t entries = length / 3;
        if (h_.colour == png::palette && entries > (std::size_t{1} << h_.depth)) {
            in_.fail_binary(pos, "PLTE chunk has " + std::to_string(entries) +
                                     " entries, more than bit depth " + std::to_string(h_.depth) +
                                     " can index");
        }
        // Ignored for RGB and RGBA, where it is only a suggestion for display.
        if (h_.colour != png::palette) return;
        palette_.resize(entries);
        for (std::size_t i = 0; i < entries; ++i)
            for (int c = 0; c < 3; ++c)
                palette_[i][c] = static_cast<float>(in_.data()[data + 3 * i + c]) / 255.0f;
    }

    std::size_t bits_per_pixel() const {
        return static_cast<std::size_t>(png::samples_per_pixel(h_.colour) * h_.depth);
    }
    std::size_t row_bytes(std::uint64_t pixels) const {
        return static_cast<std::size_t>((pixels * bits_per_pixel() + 7) / 8);
    }

    // The size of the filtered data: per pass, one filter byte and the packed samples per row.
    std::uint64_t expected_size() const {
        std::uint64_t total = 0;
        for (int p = 0; p < (h_.interlace ? 7 : 1); ++p) {
            const png::Pass s = h_.interlace ? png::adam7[p] : png::Pass{0, 0, 1, 1};
            const std::uint64_t w = png::pass_extent(h_.width, s.x0, s.dx),
                                h = png::pass_extent(h_.height, s.y0, s.dy);
            if (w != 0 && h != 0) total += h * (1 + row_bytes(w));
        }
        return total;
    }

    std::size_t file_offset(std::size_t stream_offset) const {
        for (const Segment& s : idat_)
            if (stream_offset < s.stream_offset + s.length)
                return s.file_offset + (stream_offset - s.stream_offset);
        return idat_.back().file_offset + idat_.back().length;
    }

    std::vector<unsigned char> inflate() {
        const std::uint64_t expected = expected_size();
        const std::size_t first = idat_.front().file_offset;
        // A bomb claims a size its compressed data cannot possibly hold: reject it before
        // allocating the output.
        if (expected > max_inflate_ratio * idat_total_ + 64) {
            in_.fail_binary(first, "IDAT data of " + std::to_string(idat_total_) +
                                       " bytes cannot inflate to the " + std::to_string(expected) +
                                       " bytes of a " + std::to_string(h_.width) + "x" +
                                       std::to_string(h_.height) + " image");
        }
        std::vector<unsigned char> stream;
        stream.reserve(idat_total_);
        for (const Segment& s : idat_)
            stream.insert(stream.end(), in_.data() + s.file_offset,
                          in_.data() + s.file_offset + s.length);
        try {
            return zlib_decompress(stream, static_cast<std::size_t>(expected));
        } catch (const ZlibError& e) {
            in_.fail_binary(file_offset(e.offset()), std::string("IDAT: ") + e.what());
        }
    }

    [[noreturn]] void bad_index(int x, int y, unsigned index) const {
        in_.fail_binary(idat_.front().file_offset,
                        "IDAT: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") has palette index " + std::to_string(index) + ", but PLTE has " +
                            std::to_string(palette_.size()) + " entries");
    }

    // Undoes the filters of one pass (section 9.2) and hands each row to
    // store(row, pixels, x0, dx, y): pixels x0, x0 + dx, ... of image row y.
    template <class Store>
    void decode_pass(std::vector<unsigned char>& raw, const png::Pass& pass, int p, const Store& store) {
        const std::uint64_t w = png::pass_extent(h_.width, pass.x0, pass.dx);
        const std::uint64_t h = png::pass_extent(h_.height, pass.y0, pass.dy);
        if (w == 0 || h == 0) return;
        const std::size_t n = row_bytes(w);
        const std::size_t bpp = std::max<std::size_t>(1, bits_per_pixel() / 8);
        std::vector<unsigned char> zero(n, 0);
        const unsigned char* above = zero.data();
        for (std::uint64_t j = 0; j < h; ++j) {
            unsigned char* row = raw.data() + pos_ + 1;
            const int filter = row[-1];
            unfilter(filter, row, above, n, bpp, j, p);
            store(row, w, pass.x0, pass.dx, static_cast<int>(pass.y0 + j * static_cast<std::uint64_t>(pass.dy)));
            above = row;
            pos_ += n + 1;
        }
    }

    void unfilter(int filter, unsigned char* row, const unsigned char* above, std::size_t n,
                  std::size_t bpp, std::uint64_t j, int p) const {
        switch (filter) {
            case png::none:
                return;
            case png::sub:
                for (std::size_t i = bpp; i < n; ++i)
                    row[i] = static_cast<unsigned char>(row[i] + row[i - bpp]);
                return;
            case png::up:
                for (std::size_t i = 0; i < n; ++i)
                    row[i] = static_cast<unsigned char>(row[i] + above[i]);
                return;
            case png::average:
                for (std::size_t i = 0; i < n; ++i) {
                    const int a = i >= bpp ? row[i - bpp] : 0;
                    row[i] = static_cast<unsigned char>(row[i] + ((a + above[i]) >> 1));
                }
                return;
            case png::paeth:
                for (std::size_t i = 0; i < n; ++i) {
                    const int a = i >= bpp ? row[i - bpp] : 0, c = i >= bpp ? above[i - bpp] : 0;
                    row[i] =
                        static_cast<unsigned char>(row[i] + png::paeth_predictor(a, above[i], c));
                }
                return;
            default:
                in_.fail_binary(
                    idat_.front().file_offset,
                    "IDAT: row " + std::to_string(j) +
                        (h_.interlace ? " of Adam7 pass " + std::to_string(p + 1) : "") +
                        " has filter type " + std::to_string(filter) + ", expected 0-4");
        }
    }

    // Samples of a row, unpacked (most significant bits first for depths below 8, big-endian
    // for 16) and scaled, into pixels x0, x0 + dx, ... of image row y.
    void store_row(const unsigned char* row, std::uint64_t w, int x0, int dx, int y,
                   Image& image) const {
        const int spp = png::samples_per_pixel(h_.colour);
        const unsigned max_code = (1u << h_.depth) - 1;
        const float scale = 1.0f / static_cast<float>(max_code);
        auto sample = [&](std::size_t k) -> unsigned {
            switch (h_.depth) {
                case 16:
                    return unsigned{row[2 * k]} << 8 | row[2 * k + 1];
                case 8:
                    return row[k];
                default: {
                    const std::size_t bit = k * static_cast<std::size_t>(h_.depth);
                    return (row[bit / 8] >> (8 - h_.depth - static_cast<int>(bit % 8))) & max_code;
                }
            }
        };
        std::span<float> out = image.row(y);
        for (std::uint64_t i = 0; i < w; ++i) {
            float* px =
                out.data() + 3 * (static_cast<std::size_t>(x0) +
                                  static_cast<std::size_t>(i) * static_cast<std::size_t>(dx));
            const std::size_t k = static_cast<std::size_t>(i) * static_cast<std::size_t>(spp);
            if (h_.colour == png::palette) {
                const unsigned index = sample(k);
                if (index >= palette_.size()) bad_index(x0 + static_cast<int>(i) * dx, y, index);
                std::copy(palette_[index].begin(), palette_[index].end(), px);
            } else if (spp >= 3) {
                for (int c = 0; c < 3; ++c)
                    px[c] = static_cast<float>(sample(k + static_cast<std::size_t>(c))) * scale;
            } else {
                px[0] = px[1] = px[2] = static_cast<float>(sample(k)) * scale;
            }
        }
    }

    void info(LoadedImage& out) const {
        out.info.format = "png";
        out.info.ldr = true;  // code values: --input-encoding applies
        auto& f = out.info.fields;
        f.emplace_back("bit depth", std::to_string(h_.depth));
        f.emplace_back("colour type", std::to_string(h_.colour) + " (" +
                                          std::string(png::colour_type_name(h_.colour)) + ")");
        f.emplace_back("interlace", h_.interlace ? "Adam7" : "none");
        if (!palette_.empty()) f.emplace_back("palette entries", std::to_string(palette_.size()));
        std::string list;
        for (const auto& [type, count] : chunks_)
            list +=
                (list.empty() ? "" : ", ") + type + (count > 1 ? " x" + std::to_string(count) : "");
        f.emplace_back("chunks", list);
        if (h_.colour == png::grey_alpha || h_.colour == png::rgba)
            out.warnings.push_back(quote_name(in_.path()) + ": the PNG alpha channel was dropped");
    }

    const Input& in_;
    Header h_;
    std::vector<std::array<float, 3>> palette_;
    std::vector<Segment> idat_;
    std::size_t idat_total_ = 0;
    std::size_t end_ = 0;
    std::size_t pos_ = 0;  // next filter byte in the inflated data
    std::vector<std::pair<std::string, int>> chunks_;
};

}  // namespace

bool sniff_png(std::span<const unsigned char> head) {
    return head.size() >= 8 &&
           std::equal(png::signature.begin(), png::signature.end(), head.begin());
}

LoadedImage read_png(std::span<const unsigned char> bytes, const std::string& path,
                     const ReadOptions& options) {
    const Input in(bytes, path, options);
    return Reader(in).read();
}

std::optional<LdrCodes> read_png_codes(std::span<const unsigned char> bytes, const std::string& path,
                                       const ReadOptions& options) {
    if (!sniff_png(bytes.first(std::min<std::size_t>(bytes.size(), 8)))) return std::nullopt;
    const Input in(bytes, path, options);
    return Reader(in).read_codes();
}

}  // namespace hdrtone::io
