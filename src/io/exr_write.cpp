// SPDX-License-Identifier: MIT
// The OpenEXR writer: one scanline part with channels B, G, R (HALF, rounded to nearest even,
// or FLOAT), increasing line order, data window = display window = the image, the standard
// attributes and Rec. 709 chromaticities; a row writer, which the whole-image write goes
// through.

#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"
#include "io/bytes.hpp"
#include "io/exr.hpp"
#include "io/half.hpp"
#include "io/row_io.hpp"

namespace hdrtone::io {

namespace {

using namespace exr;

void attribute(std::string& out, const char* name, const char* type, const std::string& value) {
    out += name;
    out += '\0';
    out += type;
    out += '\0';
    append_le32(out, static_cast<std::uint32_t>(value.size()));
    out += value;
}

std::string floats(std::initializer_list<float> values) {
    std::string s;
    for (float v : values) append_le32(s, std::bit_cast<std::uint32_t>(v));
    return s;
}

std::string ints(std::initializer_list<std::int32_t> values) {
    std::string s;
    for (auto v : values) append_le32(s, static_cast<std::uint32_t>(v));
    return s;
}

Compression file_compression(ExrWriteOptions::Compression c) {
    switch (c) {
        case ExrWriteOptions::Compression::none: return Compression::none;
        case ExrWriteOptions::Compression::rle: return Compression::rle;
        case ExrWriteOptions::Compression::zips: return Compression::zips;
        case ExrWriteOptions::Compression::zip: return Compression::zip;
        case ExrWriteOptions::Compression::piz: return Compression::piz;
    }
    return Compression::zip;
}

// The header: the channels, the standard attributes and Rec. 709 chromaticities.
std::string make_header(const std::vector<Channel>& channels, Compression compression, int w, int h) {
    std::string header = "\x76\x2f\x31\x01";
    append_le32(header, 2);
    std::string chlist;
    for (const Channel& c : channels) {
        chlist += c.name;
        chlist += '\0';
        append_le32(chlist, static_cast<std::uint32_t>(c.type));
        chlist += std::string(4, '\0');  // pLinear, reserved
        append_le32(chlist, 1);
        append_le32(chlist, 1);
    }
    chlist += '\0';
    attribute(header, "channels", "chlist", chlist);
    const Chromaticities& c709 = rec709_chromaticities;
    attribute(header, "chromaticities", "chromaticities",
              floats({static_cast<float>(c709.red_x), static_cast<float>(c709.red_y), static_cast<float>(c709.green_x),
                      static_cast<float>(c709.green_y), static_cast<float>(c709.blue_x), static_cast<float>(c709.blue_y),
                      static_cast<float>(c709.white_x), static_cast<float>(c709.white_y)}));
    attribute(header, "compression", "compression", std::string(1, static_cast<char>(compression)));
    attribute(header, "dataWindow", "box2i", ints({0, 0, w - 1, h - 1}));
    attribute(header, "displayWindow", "box2i", ints({0, 0, w - 1, h - 1}));
    attribute(header, "lineOrder", "lineOrder", std::string(1, '\0'));
    attribute(header, "pixelAspectRatio", "float", floats({1.0f}));
    attribute(header, "screenWindowCenter", "v2f", floats({0.0f, 0.0f}));
    attribute(header, "screenWindowWidth", "float", floats({1.0f}));
    header += '\0';
    return header;
}


// The writer behind both paths. Rows are gathered into blocks; the blocks of each band (all
// of them for a whole image) are compressed in parallel and written in order. The offset table
// comes before the chunks: on a seekable output it is written as zeros first and filled in at
// the end (the streamed path); otherwise every chunk is kept until finish(), which writes the
// header, the table and the chunks (write_exr to memory or a FIFO). Same bytes either way.
class ExrRowWriter final : public RowWriter {
public:
    ExrRowWriter(int width, int height, const WriteOptions& options, ByteSink& out, OutputSink* seekable)
        : width_(width), out_(out), seekable_(seekable) {
        compression_ = file_compression(options.exr.compression);
        half_ = options.exr.type == ExrWriteOptions::PixelType::half;
        const PixelType type = half_ ? PixelType::half : PixelType::float32;
        channels_ = {{"B", type}, {"G", type}, {"R", type}};
        header_ = make_header(channels_, compression_, width, height);
        lines_ = lines_per_block(compression_);
        blocks_ = (height + lines_ - 1) / lines_;
        sizes_.reserve(static_cast<std::size_t>(blocks_));
        if (seekable_) {
            write_bytes(header_);
            write_bytes(std::string(8 * static_cast<std::size_t>(blocks_), '\0'));
        }
    }

    void write_rows(const Image& rows) override {
        int i = 0;
        if (pending_rows_ > 0) {
            i = fill_pending(rows, 0);
            if (pending_rows_ == lines_) {
                encode_blocks(pending_, 0, 1);
                pending_rows_ = 0;
            }
        }
        const int whole = (rows.height() - i) / lines_;
        encode_blocks(rows, i, whole);
        i += whole * lines_;
        if (i < rows.height()) fill_pending(rows, i);
    }

    WriteReport finish() override {
        if (pending_rows_ > 0) encode_blocks(pending_, 0, 1, pending_rows_);
        std::string table;
        std::uint64_t offset = header_.size() + 8 * static_cast<std::uint64_t>(blocks_);
        for (std::size_t size : sizes_) {
            append_le32(table, static_cast<std::uint32_t>(offset));
            append_le32(table, static_cast<std::uint32_t>(offset >> 32));
            offset += 8 + size;
        }
        if (seekable_) {
            seekable_->write_at(header_.size(), {reinterpret_cast<const unsigned char*>(table.data()), table.size()});
        } else {
            write_bytes(header_);
            write_bytes(table);
            for (const std::string& chunk : kept_) write_bytes(chunk);
        }
        WriteReport report;
        if (saturated_ > 0)
            report.warnings.push_back(std::to_string(saturated_) + " value" + (saturated_ == 1 ? " is" : "s are") +
                                      " beyond the half-float range and written as +-65504 (--exr-type float keeps them)");
        return report;
    }

private:
    void write_bytes(const std::string& s) { out_.write({reinterpret_cast<const unsigned char*>(s.data()), s.size()}); }

    // Copies rows from `i` on into the pending block until it is full; returns the next row.
    int fill_pending(const Image& rows, int i) {
        if (pending_.width() != width_) pending_ = Image(width_, lines_, Image::Uninitialized{});
        for (; i < rows.height() && pending_rows_ < lines_; ++i, ++pending_rows_)
            std::memcpy(pending_.row(pending_rows_).data(), rows.row(i).data(), rows.row(i).size_bytes());
        return i;
    }

    // Compresses `count` blocks of `lines_` rows of `rows` from row `first` on (the last one
    // `last_height` rows when given) in parallel, then writes or keeps their chunks in order.
    void encode_blocks(const Image& rows, int first, int count, int last_height = 0) {
        if (count <= 0) return;
        std::vector<std::string> chunks(static_cast<std::size_t>(count));
        std::vector<std::string> errors(static_cast<std::size_t>(count));
        // HALF holds magnitudes up to 65504: larger values are written as +-65504, not infinity.
        std::vector<std::uint64_t> saturated(static_cast<std::size_t>(count), 0);
        const int block0 = static_cast<int>(sizes_.size());
        parallel_for(count, [&](int j) {
            const int height = j == count - 1 && last_height ? last_height : lines_;
            const BlockShape shape{0, (block0 + j) * lines_, width_, height};
            chunks[static_cast<std::size_t>(j)] = encode_block(rows, first + j * lines_, shape, saturated[static_cast<std::size_t>(j)],
                                                               errors[static_cast<std::size_t>(j)]);
        });
        for (const auto& e : errors)
            if (!e.empty()) throw UsageError("cannot write OpenEXR with " + compression_name(static_cast<int>(compression_)) + ": " + e);
        for (std::size_t j = 0; j < chunks.size(); ++j) {
            saturated_ += saturated[j];
            sizes_.push_back(chunks[j].size() - 8);
            if (seekable_) {
                write_bytes(chunks[j]);
            } else {
                kept_.push_back(std::move(chunks[j]));
            }
        }
    }

    // One chunk (its header, then the block compressed, or raw when that is not smaller).
    std::string encode_block(const Image& rows, int first, const BlockShape& shape, std::uint64_t& saturated,
                             std::string& error) const {
        constexpr float half_max = 65504.0f;
        const std::size_t sample = half_ ? 2 : 4;
        const int w = width_;
        std::vector<unsigned char> raw(static_cast<std::size_t>(shape.height) * 3 * w * sample);
        unsigned char* p = raw.data();
        for (int y = 0; y < shape.height; ++y) {
            const float* row = rows.row(first + y).data();
            for (int k = 2; k >= 0; --k) {  // B, G, R
                if (half_) {
                    for (int x = 0; x < w; ++x, p += 2) {
                        float f = row[3 * x + k];
                        if (std::fabs(f) > half_max) {
                            f = std::copysign(half_max, f);
                            ++saturated;
                        }
                        const std::uint16_t v = float_to_half(f);
                        p[0] = static_cast<unsigned char>(v);
                        p[1] = static_cast<unsigned char>(v >> 8);
                    }
                } else {
                    for (int x = 0; x < w; ++x, p += 4) {
                        const std::uint32_t v = std::bit_cast<std::uint32_t>(row[3 * x + k]);
                        for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
                    }
                }
            }
        }
        std::vector<unsigned char> z;
        try {
            z = compress_block(compression_, raw, channels_, shape);
        } catch (const CodecError& e) {
            error = e.what();
            return {};
        }
        const std::vector<unsigned char>& data = z.size() < raw.size() ? z : raw;
        std::string chunk;
        chunk.reserve(8 + data.size());
        append_le32(chunk, static_cast<std::uint32_t>(shape.y0));
        append_le32(chunk, static_cast<std::uint32_t>(data.size()));
        chunk.append(reinterpret_cast<const char*>(data.data()), data.size());
        return chunk;
    }

    int width_;
    ByteSink& out_;
    OutputSink* seekable_;
    Compression compression_ = Compression::zip;
    bool half_ = true;
    std::vector<Channel> channels_;
    std::string header_;
    int lines_ = 1, blocks_ = 0;
    std::vector<std::size_t> sizes_;  // compressed size of each block written or kept
    std::vector<std::string> kept_;   // the chunks, when the output cannot seek
    std::uint64_t saturated_ = 0;
    Image pending_;  // rows of a block not complete yet
    int pending_rows_ = 0;
};

}  // namespace

WriteReport write_exr(const Image& image, const WriteOptions& options, ByteSink& out) {
    if (image.empty()) throw UsageError("cannot write an empty image as OpenEXR");
    auto* sink = dynamic_cast<OutputSink*>(&out);
    ExrRowWriter writer(image.width(), image.height(), options, out, sink && sink->seekable() ? sink : nullptr);
    return write_through_rows(image, writer);
}

std::unique_ptr<RowWriter> exr_row_writer(const RowWriterSetup& setup) {
    auto* out = dynamic_cast<OutputSink*>(setup.out);
    if (!out || !out->seekable() || setup.width <= 0 || setup.height <= 0) return nullptr;
    return std::make_unique<ExrRowWriter>(setup.width, setup.height, *setup.options, *out, out);
}

}  // namespace hdrtone::io
