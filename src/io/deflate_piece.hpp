// SPDX-License-Identifier: MIT
#pragma once
// One piece of a DEFLATE stream (the compressor behind ZlibWriter).

#include <cstddef>
#include <span>
#include <vector>

namespace hdrtone::io::deflate {

// DEFLATE blocks for window[dictionary, size) appended to `out`, with matches reaching back into
// window[0, dictionary) (at most 32 KiB are used). A final piece ends with a final block, padded
// to a byte; any other ends with an empty stored block, so that pieces concatenate.
void deflate_piece(std::span<const unsigned char> window, std::size_t dictionary, int level,
                   bool final, std::vector<unsigned char>& out);

}  // namespace hdrtone::io::deflate
