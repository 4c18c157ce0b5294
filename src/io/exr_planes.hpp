// SPDX-License-Identifier: MIT
#pragma once
// The per-channel planes that PIZ, PXR24 and B44 work on: how many samples each channel has in
// a block, and where its plane starts in a buffer of 16-bit words (PIZ, B44). Shared by the
// codec files only; the block layout itself is described in exr_codec.hpp.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "io/bytes.hpp"
#include "io/exr_codec.hpp"

namespace hdrtone::io::exr {

struct ChannelPlane {
    PixelType type = PixelType::half;
    int y_sampling = 1;
    bool p_linear = false;
    std::size_t nx = 0, ny = 0;  // samples per line, lines
    std::size_t words = 1;       // 16-bit words per sample (HALF 1, UINT and FLOAT 2)
    std::size_t start = 0;       // first word of the plane in the planar buffer
};

// The planes of `channels` for `shape`; `total_words` receives the sum of their sizes. Throws
// CodecError when a sampling is not positive or when the planes do not add up to `block_bytes`
// (the size the caller computed for the block), so the codecs never index past their buffers.
inline std::vector<ChannelPlane> channel_planes(std::span<const Channel> channels,
                                                const BlockShape& shape, std::size_t block_bytes,
                                                std::size_t& total_words) {
    if (shape.width < 0 || shape.height < 0) {
        throw CodecError("expected a block of non-negative size, found " +
                         std::to_string(shape.width) + "x" + std::to_string(shape.height));
    }
    std::vector<ChannelPlane> planes;
    planes.reserve(channels.size());
    std::size_t words = 0;
    for (const Channel& c : channels) {
        if (c.x_sampling < 1 || c.y_sampling < 1) {
            throw CodecError("expected positive sampling for channel \"" + c.name + "\", found " +
                             std::to_string(c.x_sampling) + "x" + std::to_string(c.y_sampling));
        }
        ChannelPlane p;
        p.type = c.type;
        p.y_sampling = c.y_sampling;
        p.p_linear = c.p_linear && c.type == PixelType::half;
        p.nx = static_cast<std::size_t>(sampled_count(shape.x0, shape.width, c.x_sampling));
        p.ny = static_cast<std::size_t>(sampled_count(shape.y0, shape.height, c.y_sampling));
        p.words = type_size(c.type) / 2;
        p.start = words;
        words += p.nx * p.ny * p.words;      // each term < 2^63: nx, ny < 2^31
        if (words > block_bytes / 2) break;  // the check below reports it, before any wrap
        planes.push_back(p);
    }
    if (words * 2 != block_bytes) {
        throw CodecError("expected the channels to fill the block's " +
                         std::to_string(block_bytes) + " bytes, found " +
                         std::to_string(words * 2) + " bytes of samples");
    }
    total_words = words;
    return planes;
}

// Whether line y (absolute) holds samples of a channel with this vertical sampling.
inline bool has_line(int y, int y_sampling) {
    const int r = y % y_sampling;
    return r == 0;  // also right for negative y: -4 % 2 == 0, -3 % 2 == -1
}

// The block's bytes, line by line, to the channel planes (16-bit words)...
inline void to_planes(std::span<const unsigned char> bytes, std::span<std::uint16_t> words,
                      const std::vector<ChannelPlane>& planes, const BlockShape& shape) {
    std::vector<std::size_t> at(planes.size());
    for (std::size_t c = 0; c < planes.size(); ++c) at[c] = planes[c].start;
    const unsigned char* p = bytes.data();
    for (int y = shape.y0; y < shape.y0 + shape.height; ++y) {
        for (std::size_t c = 0; c < planes.size(); ++c) {
            if (!has_line(y, planes[c].y_sampling)) continue;
            const std::size_t n = planes[c].nx * planes[c].words;
            std::uint16_t* w = words.data() + at[c];
            for (std::size_t i = 0; i < n; ++i) w[i] = load_le16(p + 2 * i);
            at[c] += n;
            p += 2 * n;
        }
    }
}

// ... and back.
inline void from_planes(std::span<const std::uint16_t> words, std::span<unsigned char> bytes,
                        const std::vector<ChannelPlane>& planes, const BlockShape& shape) {
    std::vector<std::size_t> at(planes.size());
    for (std::size_t c = 0; c < planes.size(); ++c) at[c] = planes[c].start;
    unsigned char* p = bytes.data();
    for (int y = shape.y0; y < shape.y0 + shape.height; ++y) {
        for (std::size_t c = 0; c < planes.size(); ++c) {
            if (!has_line(y, planes[c].y_sampling)) continue;
            const std::size_t n = planes[c].nx * planes[c].words;
            const std::uint16_t* w = words.data() + at[c];
            for (std::size_t i = 0; i < n; ++i) {
                p[2 * i] = static_cast<unsigned char>(w[i]);
                p[2 * i + 1] = static_cast<unsigned char>(w[i] >> 8);
            }
            at[c] += n;
            p += 2 * n;
        }
    }
}

}  // namespace hdrtone::io::exr
