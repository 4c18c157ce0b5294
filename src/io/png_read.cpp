// SPDX-License-Identifier: MIT
// PNG reader: every colour type and bit depth of PNG spec section 11.2.2, all five filters,
// Adam7 or not. Values load linearly as stored code / (2^depth - 1) (palette entries / 255);
// alpha is dropped. Every chunk's length and CRC is checked, unknown critical chunks are
// rejected, and the image size is checked before anything is allocated or inflated.

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hdrtone/error.hpp"
#include "io/checksum.hpp"
#include "io/deflate.hpp"
#include "io/formats.hpp"
#include "io/inflate_stream.hpp"
#include "io/input.hpp"
#include "io/png.hpp"
#include "io/row_io.hpp"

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

// The file's bytes as the chunk walk asks for them: held whole (read_png) or read from the
// file a chunk header at a time (the row reader, which never holds the file).
class Bytes {
  public:
    virtual ~Bytes() = default;
    virtual std::size_t size() const = 0;
    // The n bytes at `offset` (within the file), valid until the next call.
    virtual const unsigned char* at(std::size_t offset, std::size_t n) = 0;
    // crc32 of the n bytes at `offset`.
    virtual std::uint32_t crc(std::size_t offset, std::size_t n) = 0;
};

class MemoryBytes final : public Bytes {
  public:
    explicit MemoryBytes(std::span<const unsigned char> bytes) : bytes_(bytes) {}
    std::size_t size() const override { return bytes_.size(); }
    const unsigned char* at(std::size_t offset, std::size_t) override { return bytes_.data() + offset; }
    std::uint32_t crc(std::size_t offset, std::size_t n) override { return crc32(bytes_.subspan(offset, n)); }

  private:
    std::span<const unsigned char> bytes_;
};

// The chunk structure of a PNG and the decoding of its rows, shared by read_png (which
// inflates the IDAT data whole) and the row reader (which inflates it a row at a time).
class Reader {
  public:
    Reader(Bytes& bytes, const std::string& path, const ReadOptions& options)
        : src_(bytes), path_(path), options_(options) {}

    // The signature, every chunk (lengths, CRCs, order) up to IEND, IHDR and PLTE.
    void read_structure() {
        if (src_.size() < 8 || !std::equal(png::signature.begin(), png::signature.end(), src_.at(0, 8)))
            fail(0, "not a PNG file: the 8-byte signature is missing");
        read_chunks();
    }

    LoadedImage read() {
        read_structure();
        std::vector<unsigned char> raw = inflate();
        LoadedImage out;
        out.image = Image(static_cast<int>(h_.width), static_cast<int>(h_.height));
        for (int p = 0; p < (h_.interlace ? 7 : 1); ++p) {
            const png::Pass pass = h_.interlace ? png::adam7[p] : png::Pass{0, 0, 1, 1};
            decode_pass(raw, pass, p, [&](const unsigned char* row, std::uint64_t w, int x0, int dx, int y) {
                store_row(row, w, x0, dx, y, out.image.row(y));
            });
        }
        info(out);
        return out;
    }

    // The same file as 8-bit code values, for bit depth 8 (TMQI's input): no float image.
    // nullopt for other depths (the caller reads the image).
    std::optional<LdrCodes> read_codes() {
        read_structure();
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

    const Header& header() const { return h_; }
    const std::vector<Segment>& segments() const { return idat_; }
    std::size_t idat_total() const { return idat_total_; }

    [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
        Input({}, path_, options_, offset).fail_binary(0, message);
    }

    // A bomb claims a size its compressed data cannot possibly hold: rejected before the
    // output is allocated (or inflated). Returns the size of the filtered data.
    std::uint64_t check_inflatable() const {
        const std::uint64_t expected = expected_size();
        if (expected > max_inflate_ratio * idat_total_ + 64) {
            fail(idat_.front().file_offset, "IDAT data of " + std::to_string(idat_total_) +
                                                " bytes cannot inflate to the " + std::to_string(expected) +
                                                " bytes of a " + std::to_string(h_.width) + "x" +
                                                std::to_string(h_.height) + " image");
        }
        return expected;
    }

    [[noreturn]] void fail_inflate(const ZlibError& e) const {
        fail(file_offset(e.offset()), std::string("IDAT: ") + e.what());
    }

  private:
    // Section 5.3 and 5.6: chunks, their order and their CRCs, up to IEND.
    void read_chunks() {
        std::size_t pos = 8;
        bool idat_done = false;
        for (;;) {
            if (src_.size() - pos < 12) {
                if (pos == src_.size()) fail(pos, "file ends without an IEND chunk");
                fail(pos, "truncated chunk: " + std::to_string(src_.size() - pos) +
                              " bytes left, a chunk takes at least 12");
            }
            const unsigned char* p = src_.at(pos, 8);
            const std::uint32_t length = be32(p);
            const std::string type(reinterpret_cast<const char*>(p + 4), 4);
            for (unsigned char c : type)
                if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z')))
                    fail(pos + 4,
                                    "chunk type " + quote(type) + " is not four ASCII letters");
            if (length > 0x7fffffffu)
                fail(pos, "chunk " + type + " length " + std::to_string(length) +
                                         " exceeds 2^31 - 1");
            if (length > src_.size() - pos - 12) {
                fail(pos, "chunk " + type + " of " + std::to_string(length) +
                              " bytes runs past the end of the file (" +
                              std::to_string(src_.size() - pos - 12) + " bytes left)");
            }
            const std::size_t data = pos + 8, crc_at = data + length;
            const std::uint32_t stored = be32(src_.at(crc_at, 4));
            const std::uint32_t computed = src_.crc(pos + 4, 4 + std::size_t{length});
            if (stored != computed)
                fail(crc_at, "chunk " + type + " CRC is " + hex32(stored) +
                                            ", computed " + hex32(computed));
            if (chunks_.empty() && type != "IHDR")
                fail(pos, "first chunk is " + type + ", expected IHDR");
            note_chunk(type);
            if (!idat_.empty() && type != "IDAT") idat_done = true;

            if (type == "IHDR") {
                if (h_.depth != 0) fail(pos, "second IHDR chunk");
                ihdr(data, length);
            } else if (type == "PLTE") {
                plte(pos, data, length);
            } else if (type == "IDAT") {
                if (idat_done) fail(pos, "IDAT chunks are not consecutive");
                if (h_.colour == png::palette && palette_.empty())
                    fail(pos, "palette image has no PLTE chunk before its IDAT");
                idat_.push_back({idat_total_, data, length});
                idat_total_ += length;
            } else if (type == "IEND") {
                if (length != 0)
                    fail(
                        pos, "IEND chunk has " + std::to_string(length) + " bytes, expected 0");
                end_ = pos;
                break;
            } else if (!(static_cast<unsigned char>(type[0]) & 0x20)) {
                // Section 5.4: bit 5 of the first byte clear means the chunk is critical.
                fail(pos + 4, "unknown critical chunk " + type);
            }
            pos = crc_at + 4;
        }
        if (idat_.empty()) fail(end_, "no IDAT chunk before IEND");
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
            fail(data - 8,
                            "IHDR chunk has " + std::to_string(length) + " bytes, expected 13");
        const unsigned char* p = src_.at(data, 13);
        h_.width = be32(p);
        h_.height = be32(p + 4);
        h_.depth = p[8];
        h_.colour = p[9];
        h_.interlace = p[12];
        if (h_.width == 0 || h_.height == 0 || h_.width > 0x7fffffffu || h_.height > 0x7fffffffu) {
            fail(data, "IHDR image size " + std::to_string(h_.width) + "x" +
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
                fail(data + 9, "IHDR colour type " + std::to_string(h_.colour) +
                                              " is not 0, 2, 3, 4 or 6");
        }
        if (!ok_depth) {
            fail(data + 8, "IHDR bit depth " + std::to_string(d) +
                                          " is not allowed for colour type " +
                                          std::to_string(h_.colour) + " (" +
                                          std::string(png::colour_type_name(h_.colour)) + ")");
        }
        if (p[10] != 0)
            fail(data + 10,
                            "IHDR compression method " + std::to_string(p[10]) + " is not 0");
        if (p[11] != 0)
            fail(data + 11, "IHDR filter method " + std::to_string(p[11]) + " is not 0");
        if (h_.interlace > 1)
            fail(data + 12, "IHDR interlace method " + std::to_string(h_.interlace) +
                                           " is not 0 or 1");
        Input({}, path_, options_, data).check_size(h_.width, h_.height, 0, false);
    }

    // Section 11.2.3.
    void plte(std::size_t pos, std::size_t data, std::uint32_t length) {
        if (!palette_.empty()) fail(pos, "second PLTE chunk");
        if (!idat_.empty()) fail(pos, "PLTE chunk after IDAT");
        if (h_.colour == png::grey || h_.colour == png::grey_alpha)
            fail(pos, "PLTE chunk in a greyscale image");
        if (length == 0 || length % 3 != 0 || length > 768)
            fail(pos, "PLTE chunk has " + std::to_string(length) +
                                     " bytes, expected 3 to 768 in steps of 3");
        const std::size_t entries = length / 3;
        if (h_.colour == png::palette && entries > (std::size_t{1} << h_.depth)) {
            fail(pos, "PLTE chunk has " + std::to_string(entries) +
                                     " entries, more than bit depth " + std::to_string(h_.depth) +
                                     " can index");
        }
        // Ignored for RGB and RGBA, where it is only a suggestion for display.
        if (h_.colour != png::palette) return;
        palette_.resize(entries);
        const unsigned char* p = src_.at(data, length);
        for (std::size_t i = 0; i < entries; ++i)
            for (int c = 0; c < 3; ++c) palette_[i][c] = static_cast<float>(p[3 * i + c]) / 255.0f;
    }

  public:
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
        const std::uint64_t expected = check_inflatable();
        std::vector<unsigned char> stream;
        stream.reserve(idat_total_);
        for (const Segment& s : idat_) {
            const unsigned char* d = src_.at(s.file_offset, s.length);
            stream.insert(stream.end(), d, d + s.length);
        }
        try {
            return zlib_decompress(stream, static_cast<std::size_t>(expected));
        } catch (const ZlibError& e) {
            fail_inflate(e);
        }
    }


    [[noreturn]] void bad_index(int x, int y, unsigned index) const {
        fail(idat_.front().file_offset,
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
                fail(
                    idat_.front().file_offset,
                    "IDAT: row " + std::to_string(j) +
                        (h_.interlace ? " of Adam7 pass " + std::to_string(p + 1) : "") +
                        " has filter type " + std::to_string(filter) + ", expected 0-4");
        }
    }

    // Samples of a row, unpacked (most significant bits first for depths below 8, big-endian
    // for 16) and scaled, into pixels x0, x0 + dx, ... of image row y.
    void store_row(const unsigned char* row, std::uint64_t w, int x0, int dx, int y,
                   std::span<float> out) const {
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
            out.warnings.push_back(quote_name(path_) + ": the PNG alpha channel was dropped");
    }

  private:
    Bytes& src_;
    const std::string& path_;
    const ReadOptions& options_;
    Header h_;
    std::vector<std::array<float, 3>> palette_;
    std::vector<Segment> idat_;
    std::size_t idat_total_ = 0;
    std::size_t end_ = 0;
    std::size_t pos_ = 0;  // next filter byte in the inflated data
    std::vector<std::pair<std::string, int>> chunks_;
};

// The file read where the chunk walk asks (a chunk header, IHDR, PLTE) and summed in blocks
// for the CRCs: the row reader never holds more of it than a block.
class FileBytes final : public Bytes {
  public:
    FileBytes(std::FILE* file, std::size_t size, const std::string& path) : file_(file), size_(size), path_(path) {}
    std::size_t size() const override { return size_; }
    const unsigned char* at(std::size_t offset, std::size_t n) override {
        buffer_.resize(n);
        load(offset, buffer_);
        return buffer_.data();
    }
    std::uint32_t crc(std::size_t offset, std::size_t n) override {
        std::uint32_t c = 0;
        buffer_.resize(std::min(n, block));
        for (std::size_t done = 0; done < n;) {
            const std::size_t k = std::min(block, n - done);
            load(offset + done, std::span(buffer_).first(k));
            c = crc32(std::span(buffer_).first(k), c);
            done += k;
        }
        return c;
    }
    // The bytes at `offset`, for the inflater.
    void load(std::size_t offset, std::span<unsigned char> out) {
        if (::fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0 ||
            std::fread(out.data(), 1, out.size(), file_) != out.size())
            throw Error(path_, "cannot read bytes " + std::to_string(offset) + " to " +
                                   std::to_string(offset + out.size()) + " (the file changed while it was read?)");
    }

  private:
    static constexpr std::size_t block = std::size_t{1} << 16;
    std::FILE* file_;
    std::size_t size_;
    const std::string& path_;
    std::vector<unsigned char> buffer_;
};

// A non-interlaced PNG a band of rows at a time: the chunks are walked (and their CRCs checked)
// when it opens, as read_png walks them before decoding; then the IDAT data is inflated a row
// at a time (ZlibReader), each row unfiltered against the one above and stored by the code of
// read_png. Errors come in read_png's order: a zlib error anywhere in the stream before a bad
// filter type or palette index, which therefore first inflates the rest of the stream.
class PngRowReader final : public BasicRowReader {
  public:
    PngRowReader(RowFile f, const std::string& path, const ReadOptions& options)
        : file_(std::move(f.file)), path_(path), options_(options),
          bytes_(file_.get(), static_cast<std::size_t>(f.size), path_), reader_(bytes_, path_, options_) {
        reader_.read_structure();
        const Header& h = reader_.header();
        if (h.interlace) return;  // the caller checks interlaced() and reads the file whole
        const std::uint64_t expected = reader_.check_inflatable();
        row_bytes_ = reader_.row_bytes(h.width);
        bpp_ = std::max<std::size_t>(1, reader_.bits_per_pixel() / 8);
        row_.assign(row_bytes_ + 1, 0);
        above_.assign(row_bytes_, 0);
        zlib_ = std::make_unique<ZlibReader>(
            [this](std::span<unsigned char> out) { return next_compressed(out); }, reader_.idat_total(), expected);
        width_ = static_cast<int>(h.width);
        height_ = static_cast<int>(h.height);
        LoadedImage described;
        reader_.info(described);
        describe_input_encoding(described.info, options_);
        info_ = std::move(described.info);
        warnings_ = std::move(described.warnings);
    }
    bool interlaced() const { return reader_.header().interlace != 0; }

    int read_rows(Image& band, int max_rows) override {
        const int rows = std::min(max_rows, height() - next_);
        if (rows <= 0) return 0;
        if (band.width() != width() || band.height() != rows) band = Image(width(), rows, Image::Uninitialized{});
        for (int r = 0; r < rows; ++r, ++next_) {
            inflate(row_);
            unsigned char* row = row_.data() + 1;
            try {
                reader_.unfilter(row_[0], row, above_.data(), row_bytes_, bpp_, static_cast<std::uint64_t>(next_), 0);
                reader_.store_row(row, reader_.header().width, 0, 1, next_, band.row(r));
            } catch (const Error&) {
                finish_inflate();  // a zlib error later in the stream is the one read_png reports
                throw;
            }
            std::copy(row, row + row_bytes_, above_.begin());
        }
        if (next_ == height()) finish_inflate();
        decode_ldr_rows(band, options_);
        return rows;
    }

  private:
    std::size_t next_compressed(std::span<unsigned char> out) {
        const std::vector<Segment>& segments = reader_.segments();
        while (segment_ < segments.size() && within_ == segments[segment_].length) {
            ++segment_;
            within_ = 0;
        }
        if (segment_ == segments.size()) return 0;
        const Segment& s = segments[segment_];
        const std::size_t n = std::min(out.size(), s.length - within_);
        bytes_.load(s.file_offset + within_, out.first(n));
        within_ += n;
        return n;
    }
    void inflate(std::span<unsigned char> out) {
        try {
            zlib_->read(out);
        } catch (const ZlibError& e) {
            reader_.fail_inflate(e);
        }
    }
    void finish_inflate() {
        try {
            zlib_->finish();
        } catch (const ZlibError& e) {
            reader_.fail_inflate(e);
        }
    }

    FilePtr file_;
    std::string path_;
    ReadOptions options_;
    FileBytes bytes_;
    Reader reader_;
    std::unique_ptr<ZlibReader> zlib_;
    std::size_t row_bytes_ = 0, bpp_ = 1;
    std::vector<unsigned char> row_, above_;  // the filter byte and the row; the row above
    std::size_t segment_ = 0, within_ = 0;
    int next_ = 0;
};

}  // namespace

bool sniff_png(std::span<const unsigned char> head) {
    return head.size() >= 8 &&
           std::equal(png::signature.begin(), png::signature.end(), head.begin());
}

LoadedImage read_png(std::span<const unsigned char> bytes, const std::string& path,
                     const ReadOptions& options) {
    MemoryBytes in(bytes);
    return Reader(in, path, options).read();
}

std::optional<LdrCodes> read_png_codes(std::span<const unsigned char> bytes, const std::string& path,
                                       const ReadOptions& options) {
    if (!sniff_png(bytes.first(std::min<std::size_t>(bytes.size(), 8)))) return std::nullopt;
    MemoryBytes in(bytes);
    return Reader(in, path, options).read_codes();
}

}  // namespace hdrtone::io

namespace hdrtone::io {

std::unique_ptr<RowReader> png_row_reader(const std::filesystem::path& path, const ReadOptions& options) {
    std::optional<RowFile> f = open_row_file(path, 0);
    if (!f) return nullptr;
    try {
        auto reader = std::make_unique<PngRowReader>(std::move(*f), path.string(), options);
        if (reader->interlaced()) return nullptr;  // Adam7: read whole
        return reader;
    } catch (const Error&) {
        return nullptr;  // read_image words it
    }
}

}  // namespace hdrtone::io
