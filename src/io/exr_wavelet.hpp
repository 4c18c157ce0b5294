// SPDX-License-Identifier: MIT
#pragma once
// The 2D wavelet of OpenEXR's PIZ compression (Technical Introduction, "PIZ"): a Haar-like
// transform on 16-bit words, applied level by level to 2x2 squares whose side doubles each
// level. Values below 2^14 use an exact 14-bit average/difference; otherwise a 16-bit modular
// variant that is also lossless. The plane is data[start + x * ox + y * oy], x < nx, y < ny.

#include <cstddef>
#include <cstdint>
#include <span>

namespace hdrtone::io::exr {

// In place; `max_value` is the largest word in the plane (it selects the 14-bit variant when
// below 2^14, as the decoder must do with the same number). Throws CodecError when the plane
// does not fit in `data`.
void wavelet_encode(std::span<std::uint16_t> data, std::size_t start, std::size_t nx,
                    std::size_t ox, std::size_t ny, std::size_t oy, std::uint16_t max_value);
void wavelet_decode(std::span<std::uint16_t> data, std::size_t start, std::size_t nx,
                    std::size_t ox, std::size_t ny, std::size_t oy, std::uint16_t max_value);

}  // namespace hdrtone::io::exr
