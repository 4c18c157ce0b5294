// SPDX-License-Identifier: MIT
// The OpenEXR writer: one scanline part with channels B, G, R (HALF, rounded to nearest even,
// or FLOAT), increasing line order, data window = display window = the image, the standard
// attributes and Rec. 709 chromaticities. Blocks are compressed in parallel and written in
// order after the header and the offset table.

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

}  // namespace

WriteReport write_exr(const Image& image, const WriteOptions& options, ByteSink& out) {
    if (image.empty()) throw UsageError("cannot write an empty image as OpenEXR");
    const int w = image.width(), h = image.height();
    const Compression compression = file_compression(options.exr.compression);
    const bool half = options.exr.type == ExrWriteOptions::PixelType::half;
    const PixelType type = half ? PixelType::half : PixelType::float32;
    const std::vector<Channel> channels{{"B", type}, {"G", type}, {"R", type}};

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

    const int lines = lines_per_block(compression);
    const int blocks = (h + lines - 1) / lines;
    const std::size_t sample = half ? 2 : 4;
    std::vector<std::vector<unsigned char>> packed(static_cast<std::size_t>(blocks));
    std::vector<std::string> errors(static_cast<std::size_t>(blocks));
    // HALF holds magnitudes up to 65504: larger values are written as +-65504, not infinity
    // (counted per block, summed in order).
    std::vector<std::uint64_t> saturated(static_cast<std::size_t>(blocks), 0);
    constexpr float half_max = 65504.0f;
    parallel_for(blocks, [&](int b) {
        const BlockShape shape{0, b * lines, w, std::min(lines, h - b * lines)};
        std::vector<unsigned char> raw(static_cast<std::size_t>(shape.height) * 3 * w * sample);
        unsigned char* p = raw.data();
        for (int y = shape.y0; y < shape.y0 + shape.height; ++y) {
            const float* row = image.row(y).data();
            for (int k = 2; k >= 0; --k) {  // B, G, R
                if (half) {
                    for (int x = 0; x < w; ++x, p += 2) {
                        float f = row[3 * x + k];
                        if (std::fabs(f) > half_max) {
                            f = std::copysign(half_max, f);
                            ++saturated[static_cast<std::size_t>(b)];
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
            z = compress_block(compression, raw, channels, shape);
        } catch (const CodecError& e) {
            errors[static_cast<std::size_t>(b)] = e.what();
            return;
        }
        packed[static_cast<std::size_t>(b)] = z.size() < raw.size() ? std::move(z) : std::move(raw);
    });
    for (const auto& e : errors)
        if (!e.empty()) throw UsageError("cannot write OpenEXR with " + compression_name(static_cast<int>(compression)) + ": " + e);

    std::string table;
    std::uint64_t offset = header.size() + 8 * static_cast<std::uint64_t>(blocks);
    for (int b = 0; b < blocks; ++b) {
        const std::uint64_t v = offset;
        append_le32(table, static_cast<std::uint32_t>(v));
        append_le32(table, static_cast<std::uint32_t>(v >> 32));
        offset += 8 + packed[static_cast<std::size_t>(b)].size();
    }
    WriteReport report;
    std::uint64_t clipped = 0;
    for (std::uint64_t n : saturated) clipped += n;
    if (clipped > 0)
        report.warnings.push_back(std::to_string(clipped) + " value" + (clipped == 1 ? " is" : "s are") +
                                  " beyond the half-float range and written as +-65504 (--exr-type float keeps them)");
    out.write({reinterpret_cast<const unsigned char*>(header.data()), header.size()});
    out.write({reinterpret_cast<const unsigned char*>(table.data()), table.size()});
    for (int b = 0; b < blocks; ++b) {
        std::string chunk_header;
        append_le32(chunk_header, static_cast<std::uint32_t>(b * lines));
        append_le32(chunk_header, static_cast<std::uint32_t>(packed[static_cast<std::size_t>(b)].size()));
        out.write({reinterpret_cast<const unsigned char*>(chunk_header.data()), chunk_header.size()});
        out.write(packed[static_cast<std::size_t>(b)]);
    }
    return report;
}

}  // namespace hdrtone::io
