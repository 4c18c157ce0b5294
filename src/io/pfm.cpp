// SPDX-License-Identifier: MIT
// Portable Float Map (Paul Debevec's HDRShop format, as netpbm's pfm documents it):
//   "PF" (RGB) or "Pf" (greyscale), whitespace, width, whitespace, height, whitespace, a scale
//   whose sign gives the byte order (negative: little-endian) and whose magnitude is kept as
//   metadata, one whitespace byte, then 32-bit IEEE floats, rows from the bottom to the top.
// Floats are moved bit for bit (std::bit_cast), so round trips keep every value, negative
// zero, infinities and NaN payloads included.

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"
#include "io/bytes.hpp"
#include "io/formats.hpp"
#include "io/input.hpp"
#include "io/row_io.hpp"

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

constexpr std::uint32_t byteswap32(std::uint32_t v) {
    return v >> 24 | (v >> 8 & 0xff00) | (v << 8 & 0xff0000) | v << 24;
}

}  // namespace

bool sniff_pfm(std::span<const unsigned char> head) {
    return head.size() >= 3 && head[0] == 'P' && (head[1] == 'F' || head[1] == 'f') && is_space(head[2]);
}

namespace {

struct PfmHeader {
    bool grey = false;
    std::uint64_t width = 0, height = 0;
    double scale = 0;
    std::string scale_text;
    std::size_t raster = 0;  // offset of the first raster byte
    std::uint64_t row_bytes = 0, needed = 0;
};

PfmHeader parse_header(const Input& in) {
    // The table's reader may be called without the sniffer (fuzz/read_fuzzer --format=pfm).
    if (!sniff_pfm(in.bytes().first(std::min<std::size_t>(in.size(), 3))))
        in.fail_text(0, "expected the PFM magic number PF or Pf and whitespace");
    PfmHeader h;
    h.grey = in.data()[1] == 'f';
    HeaderCursor cursor(in);
    h.width = cursor.size("width");
    const std::size_t size_at = cursor.start();
    h.height = cursor.size("height");
    in.check_size(h.width, h.height, size_at, true);
    const std::string_view scale_text = cursor.token("scale");
    auto [p, ec] = std::from_chars(scale_text.data(), scale_text.data() + scale_text.size(), h.scale);
    if (ec != std::errc() || p != scale_text.data() + scale_text.size() || !std::isfinite(h.scale) ||
        h.scale == 0.0) {
        in.fail_text(cursor.start(), "expected the scale (a non-zero number whose sign gives the byte "
                                     "order), got " + quote(scale_text));
    }
    h.scale_text = std::string(scale_text);
    // Exactly one whitespace byte ends the header (the raster may begin with any byte).
    if (cursor.pos() >= in.size()) in.fail_text(cursor.pos(), "expected the raster after the scale, got end of file");
    h.raster = cursor.pos() + 1;
    h.row_bytes = h.width * (h.grey ? 1 : 3) * 4;
    h.needed = h.row_bytes * h.height;  // no overflow: width * height <= max_pixels
    return h;
}

void describe(const PfmHeader& h, LoadedImage& result) {
    result.info.format = "pfm";
    result.info.pfm_scale = std::fabs(h.scale);
    auto& f = result.info.fields;
    f.emplace_back("variant", h.grey ? "Pf (greyscale)" : "PF (RGB)");
    f.emplace_back("scale", number_text(std::fabs(h.scale)) + " (as written: " + h.scale_text + ")");
    f.emplace_back("byte order", h.scale < 0 ? "little-endian" : "big-endian");
}

}  // namespace

LoadedImage read_pfm(std::span<const unsigned char> bytes, const std::string& path,
                     const ReadOptions& options) {
    Input in(bytes, path, options);
    const PfmHeader hd = parse_header(in);
    const bool grey = hd.grey, little = hd.scale < 0;
    const std::uint64_t channels = grey ? 1 : 3;
    const std::uint64_t row_bytes = hd.row_bytes, needed = hd.needed;
    const std::uint64_t have = in.size() - std::min(hd.raster, in.size());
    if (have < needed) {
        in.fail_binary(in.size(), "truncated raster: " + std::to_string(hd.width) + "x" +
                                      std::to_string(hd.height) + (grey ? " grey" : " RGB") + " needs " +
                                      std::to_string(needed) + " bytes, found " + std::to_string(have));
    }

    LoadedImage result;
    if (have > needed) {
        result.warnings.push_back(quote_name(path) + ": " + std::to_string(have - needed) +
                                  " bytes after the raster ignored");
    }
    result.image = Image(static_cast<int>(hd.width), static_cast<int>(hd.height), Image::Uninitialized{});
    Image& img = result.image;
    const int w = img.width(), h = img.height();
    const unsigned char* base = in.data() + hd.raster;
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
    describe(hd, result);
    return result;
}

std::optional<LoadedImage> read_pfm_file(const std::filesystem::path& path, const ReadOptions& options) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
    const std::uint64_t file_size = std::filesystem::file_size(path, ec);
    if (ec) return std::nullopt;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!file) return std::nullopt;
    std::array<unsigned char, 512> head;
    const std::size_t got = std::fread(head.data(), 1, head.size(), file.get());
    const std::span<const unsigned char> head_bytes(head.data(), got);
    if (!sniff_pfm(head_bytes.first(std::min<std::size_t>(got, 64))) || head[1] != 'F') return std::nullopt;
    PfmHeader hd;
    try {
        // Within `head` only: a header cut short by its end fails here and takes the full path.
        hd = parse_header(Input(head_bytes, path.string(), options));
    } catch (const Error&) {
        return std::nullopt;
    }
    if (hd.raster + hd.needed != file_size) return std::nullopt;  // warnings and errors: full path
    LoadedImage result;
    result.image = Image(static_cast<int>(hd.width), static_cast<int>(hd.height), Image::Uninitialized{});
    Image& img = result.image;
    const int h = img.height();
    if (std::fseek(file.get(), static_cast<long>(hd.raster), SEEK_SET) != 0) return std::nullopt;
    // Rows bottom to top; each stored row is the bytes of one image row. They go through a
    // small reused block and a memcpy, not straight from fread into the image: measured on this
    // VM (shadow paging), a fresh page that the kernel fills costs a second fill at the
    // program's first use of it, about 300 ms per 100 MB, and a page that memcpy fills does not.
    constexpr std::uint64_t block_bytes = 1 << 20;
    const std::uint64_t rows_per_block = std::max<std::uint64_t>(1, block_bytes / hd.row_bytes);
    std::vector<unsigned char> block(rows_per_block * hd.row_bytes);
    for (int top = h - 1; top >= 0;) {
        const int count = static_cast<int>(std::min<std::uint64_t>(rows_per_block, static_cast<std::uint64_t>(top) + 1));
        const std::uint64_t bytes = static_cast<std::uint64_t>(count) * hd.row_bytes;
        if (std::fread(block.data(), 1, bytes, file.get()) != bytes) return std::nullopt;
        for (int i = 0; i < count; ++i)
            std::memcpy(img.row(top - i).data(), block.data() + i * hd.row_bytes, hd.row_bytes);
        top -= count;
    }
    const bool little = hd.scale < 0;
    if (little != (std::endian::native == std::endian::little)) {
        parallel_for_rows(h, img.width(), [&](const RowChunk& c) {
            for (int y = c.y0; y < c.y1; ++y)
                for (float& v : img.row(y)) v = std::bit_cast<float>(byteswap32(std::bit_cast<std::uint32_t>(v)));
        });
    }
    describe(hd, result);
    return result;
}

namespace {

// True when R, G and B are the same bits at every pixel (so a "Pf" file loses nothing).
bool is_grey(const Image& image) {
    for (int y = 0; y < image.height(); ++y) {
        const auto row = image.row(y);
        for (std::size_t i = 0; i + 2 < row.size(); i += 3) {
            const auto g = std::bit_cast<std::uint32_t>(row[i + 1]);
            if (std::bit_cast<std::uint32_t>(row[i]) != g || std::bit_cast<std::uint32_t>(row[i + 2]) != g) return false;
        }
    }
    return true;
}

}  // namespace

WriteReport write_pfm(const Image& image, const WriteOptions&, ByteSink& out) {
    const int w = image.width(), h = image.height();
    // A grey image (a "Pf" read back, or a grey EXR) is written as "Pf": a third of the size.
    const bool grey = !image.empty() && is_grey(image);
    const std::string header = std::string(grey ? "Pf" : "PF") + "\n" + std::to_string(w) + " " + std::to_string(h) + "\n-1\n";
    out.write({reinterpret_cast<const unsigned char*>(header.data()), header.size()});
    if (grey) {
        std::string row;
        row.reserve(4 * static_cast<std::size_t>(w));
        for (int y = h - 1; y >= 0; --y) {
            row.clear();
            const auto values = image.row(y);
            for (int x = 0; x < w; ++x) append_le32(row, std::bit_cast<std::uint32_t>(values[3 * static_cast<std::size_t>(x)]));
            out.write({reinterpret_cast<const unsigned char*>(row.data()), row.size()});
        }
        return {};
    }
    // Rows bottom to top: write row h - 1 - y at position y. On little-endian machines the
    // floats in memory are the bytes of the file: no copy.
    if constexpr (std::endian::native == std::endian::little) {
        for (int y = h - 1; y >= 0; --y) {
            const auto row = image.row(y);
            out.write({reinterpret_cast<const unsigned char*>(row.data()), row.size_bytes()});
        }
        return {};
    }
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

namespace hdrtone::io {

namespace {

// Rows from the file, bottom row first on disk: each band is read with one seek and one read
// of its rows (consecutive on disk, in reverse order).
class PfmRowReader final : public RowReader {
public:
    PfmRowReader(std::FILE* file, const PfmHeader& header, const std::string& path)
        : file_(file, &std::fclose), h_(header), path_(path) {
        LoadedImage described;
        describe(h_, described);
        info_ = std::move(described.info);
    }
    int width() const override { return static_cast<int>(h_.width); }
    int height() const override { return static_cast<int>(h_.height); }
    const FileInfo& info() const override { return info_; }
    const std::vector<std::string>& warnings() const override { return warnings_; }
    bool grey() const override { return h_.grey; }

    int read_rows(Image& band, int max_rows) override {
        const int w = width(), h = height();
        const int rows = std::min(max_rows, h - next_);
        if (rows <= 0) return 0;
        if (band.width() != w || band.height() != rows) band = Image(w, rows, Image::Uninitialized{});
        // Image rows next_ .. next_ + rows - 1 are stored rows h - next_ - rows .. h - 1 - next_.
        const std::uint64_t first_stored = static_cast<std::uint64_t>(h - next_ - rows);
        const std::uint64_t bytes = static_cast<std::uint64_t>(rows) * h_.row_bytes;
        block_.resize(bytes);
        if (::fseeko(file_.get(), static_cast<off_t>(h_.raster + first_stored * h_.row_bytes), SEEK_SET) != 0 ||
            std::fread(block_.data(), 1, bytes, file_.get()) != bytes)
            throw Error(path_, "cannot read rows " + std::to_string(next_) + " to " + std::to_string(next_ + rows - 1) +
                                   " (the file changed while it was read?)");
        const bool little = h_.scale < 0;
        const std::uint64_t channels = h_.grey ? 1 : 3;
        parallel_for_rows(rows, w, [&](const RowChunk& c) {
            for (int y = c.y0; y < c.y1; ++y) {
                const unsigned char* src = block_.data() + static_cast<std::uint64_t>(rows - 1 - y) * h_.row_bytes;
                float* dst = band.row(y).data();
                for (int x = 0; x < w; ++x) {
                    for (std::uint64_t k = 0; k < channels; ++k) {
                        const unsigned char* b = src + 4 * (x * channels + k);
                        const float v = std::bit_cast<float>(little ? load_le32(b) : load_be32(b));
                        if (h_.grey) {
                            dst[3 * x] = dst[3 * x + 1] = dst[3 * x + 2] = v;
                        } else {
                            dst[3 * x + k] = v;
                        }
                    }
                }
            }
        });
        next_ += rows;
        return rows;
    }

private:
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
    PfmHeader h_;
    std::string path_;
    FileInfo info_;
    std::vector<std::string> warnings_;
    std::vector<unsigned char> block_;
    int next_ = 0;
};

// Rows written where they belong in the file (bottom row first): the header and the raster's
// size are known from the setup, so each row's offset is.
class PfmRowWriter final : public RowWriter {
public:
    PfmRowWriter(const RowWriterSetup& setup, OutputSink& out) : setup_(setup), out_(out) {
        const std::string header = "PF\n" + std::to_string(setup.width) + " " + std::to_string(setup.height) + "\n-1\n";
        out_.write({reinterpret_cast<const unsigned char*>(header.data()), header.size()});
        raster_ = header.size();
    }
    void write_rows(const Image& rows) override {
        // The band's rows are consecutive in the file, bottom to top: one write of the band
        // with its rows reversed (a write per row costs a seek and a flush of the stdio buffer).
        const std::size_t row_bytes = 12 * static_cast<std::size_t>(setup_.width);
        const int n = rows.height();
        if (n == 0) return;
        bytes_.resize(static_cast<std::size_t>(n) * row_bytes);
        for (int i = 0; i < n; ++i) {
            unsigned char* dst = bytes_.data() + static_cast<std::size_t>(n - 1 - i) * row_bytes;
            const auto row = rows.row(i);
            if constexpr (std::endian::native == std::endian::little) {
                std::memcpy(dst, row.data(), row_bytes);
            } else {
                for (float v : row) {
                    const std::uint32_t u = std::bit_cast<std::uint32_t>(v);
                    for (int b = 0; b < 4; ++b) *dst++ = static_cast<unsigned char>(u >> (8 * b));
                }
            }
        }
        const std::uint64_t offset = raster_ + static_cast<std::uint64_t>(setup_.height - next_ - n) * row_bytes;
        out_.write_at(offset, bytes_);
        next_ += n;
    }
    WriteReport finish() override { return {}; }

private:
    RowWriterSetup setup_;
    OutputSink& out_;
    std::uint64_t raster_ = 0;
    int next_ = 0;
    std::vector<unsigned char> bytes_;
};

}  // namespace

std::unique_ptr<RowReader> pfm_row_reader(const std::filesystem::path& path, const ReadOptions& options) {
    std::optional<RowFile> f = open_row_file(path, 512);
    if (!f) return nullptr;
    PfmHeader hd;
    try {
        // Within the head only; anything but a well-formed PFM of exactly its size is read
        // whole (read_pfm words the errors and warnings).
        hd = parse_header(Input(f->head, path.string(), options));
    } catch (const Error&) {
        return nullptr;
    }
    if (hd.raster + hd.needed != f->size) return nullptr;
    return std::make_unique<PfmRowReader>(f->file.release(), hd, path.string());
}

std::unique_ptr<RowWriter> pfm_row_writer(const RowWriterSetup& setup) {
    auto* out = dynamic_cast<OutputSink*>(setup.out);
    if (!out || !out->seekable()) return nullptr;
    return std::make_unique<PfmRowWriter>(setup, *out);
}

}  // namespace hdrtone::io
