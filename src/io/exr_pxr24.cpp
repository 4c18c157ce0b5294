// SPDX-License-Identifier: MIT
// OpenEXR's PXR24 compression (Pixar's; Technical Introduction, "PXR24"), decoding only.
// For each line of the block and each channel sampled on it, the channel's samples are stored
// as differences from the previous sample of the same line (starting from 0), split into byte
// planes, most significant plane first: UINT 4 planes of 32-bit differences, HALF 2 planes of
// 16-bit differences, FLOAT 3 planes of differences of the upper 24 bits (the encoder rounds
// the float to 24 bits; the low byte of a decoded FLOAT is 0). All planes of the block form
// one zlib stream. Differences and sums are modulo 2^32 (2^16 for HALF).

#include <string>
#include <vector>

#include "io/deflate.hpp"
#include "io/exr_codec.hpp"
#include "io/exr_planes.hpp"

namespace hdrtone::io::exr {

namespace {

std::size_t plane_count(PixelType t) {
    switch (t) {
        case PixelType::uint:
            return 4;
        case PixelType::half:
            return 2;
        case PixelType::float32:
            return 3;
    }
    return 0;
}

}  // namespace

void decompress_pxr24(std::span<const unsigned char> in, std::span<unsigned char> out,
                      std::span<const Channel> channels, const BlockShape& shape) {
    std::size_t total_words = 0;
    const std::vector<ChannelPlane> planes =
        channel_planes(channels, shape, out.size(), total_words);
    for (const ChannelPlane& p : planes) {
        if (plane_count(p.type) == 0) {
            throw CodecError("expected channel types UINT, HALF or FLOAT, found type " +
                             std::to_string(static_cast<int>(p.type)));
        }
    }
    if (out.empty()) {
        if (!in.empty()) {
            throw CodecError("expected no PXR24 data for an empty block, found " +
                             std::to_string(in.size()) + " bytes");
        }
        return;
    }
    // The inflated size: per sample, one byte per plane.
    std::size_t inflated = 0;
    for (const ChannelPlane& p : planes) inflated += p.nx * p.ny * plane_count(p.type);
    std::vector<unsigned char> bytes;
    try {
        bytes = zlib_decompress(in, inflated);
    } catch (const ZlibError& e) {
        throw CodecError(std::string("PXR24 zlib data (expected ") + std::to_string(inflated) +
                         " bytes): " + e.what());
    }
    const unsigned char* src = bytes.data();
    unsigned char* dst = out.data();
    for (int y = shape.y0; y < shape.y0 + shape.height; ++y) {
        for (const ChannelPlane& p : planes) {
            if (!has_line(y, p.y_sampling)) continue;
            const std::size_t n = p.nx;
            switch (p.type) {
                case PixelType::uint: {
                    std::uint32_t v = 0;
                    for (std::size_t x = 0; x < n; ++x) {
                        v += std::uint32_t{src[x]} << 24 | std::uint32_t{src[n + x]} << 16 |
                             std::uint32_t{src[2 * n + x]} << 8 | src[3 * n + x];
                        for (int b = 0; b < 4; ++b)
                            dst[4 * x + b] = static_cast<unsigned char>(v >> (8 * b));
                    }
                    break;
                }
                case PixelType::half: {
                    std::uint16_t v = 0;
                    for (std::size_t x = 0; x < n; ++x) {
                        v = static_cast<std::uint16_t>(v + (src[x] << 8 | src[n + x]));
                        dst[2 * x] = static_cast<unsigned char>(v);
                        dst[2 * x + 1] = static_cast<unsigned char>(v >> 8);
                    }
                    break;
                }
                case PixelType::float32: {
                    std::uint32_t v = 0;
                    for (std::size_t x = 0; x < n; ++x) {
                        v += std::uint32_t{src[x]} << 24 | std::uint32_t{src[n + x]} << 16 |
                             std::uint32_t{src[2 * n + x]} << 8;
                        for (int b = 0; b < 4; ++b)
                            dst[4 * x + b] = static_cast<unsigned char>(v >> (8 * b));
                    }
                    break;
                }
            }
            src += n * plane_count(p.type);
            dst += n * type_size(p.type);
        }
    }
}

}  // namespace hdrtone::io::exr
