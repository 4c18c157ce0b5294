// SPDX-License-Identifier: MIT
// Dispatch from an EXR compression to its block codec.

#include <algorithm>
#include <cstring>

#include "io/exr_codec.hpp"

namespace hdrtone::io::exr {

int lines_per_block(Compression c) {
    switch (c) {
        case Compression::none:
        case Compression::rle:
        case Compression::zips: return 1;
        case Compression::zip:
        case Compression::pxr24: return 16;
        case Compression::piz:
        case Compression::b44:
        case Compression::b44a: return 32;
        case Compression::dwaa: return 32;
        case Compression::dwab: return 256;
        case Compression::htj2k: return 16;
    }
    return 1;
}

void decompress_block(Compression c, std::span<const unsigned char> in, std::span<unsigned char> out,
                      std::span<const Channel> channels, const BlockShape& shape) {
    switch (c) {
        case Compression::none:
            if (in.size() != out.size())
                throw CodecError("uncompressed block has " + std::to_string(in.size()) + " bytes, expected " +
                                 std::to_string(out.size()));
            if (!in.empty()) std::memcpy(out.data(), in.data(), in.size());
            return;
        case Compression::rle: decompress_rle(in, out); return;
        case Compression::zips:
        case Compression::zip: decompress_zip(in, out); return;
        case Compression::piz: decompress_piz(in, out, channels, shape); return;
        case Compression::pxr24: decompress_pxr24(in, out, channels, shape); return;
        case Compression::b44:
        case Compression::b44a: decompress_b44(in, out, channels, shape); return;
        default: break;
    }
    throw CodecError("compression " + std::to_string(static_cast<int>(c)) + " is not supported");
}

std::vector<unsigned char> compress_block(Compression c, std::span<const unsigned char> raw,
                                          std::span<const Channel> channels, const BlockShape& shape) {
    switch (c) {
        case Compression::none: return {raw.begin(), raw.end()};
        case Compression::rle: return compress_rle(raw);
        case Compression::zips:
        case Compression::zip: return compress_zip(raw);
        case Compression::piz: return compress_piz(raw, channels, shape);
        default: break;
    }
    throw CodecError("compression " + std::to_string(static_cast<int>(c)) + " cannot be written");
}

}  // namespace hdrtone::io::exr
