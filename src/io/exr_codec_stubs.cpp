// SPDX-License-Identifier: MIT
// Placeholders for the PIZ, PXR24 and B44 codecs (branch exrcodec), weak so that the real
// definitions replace them when both are linked. Deleted when the codecs are merged.

#include "io/exr_codec.hpp"

namespace hdrtone::io::exr {

__attribute__((weak)) void decompress_piz(std::span<const unsigned char>, std::span<unsigned char>,
                                          std::span<const Channel>, const BlockShape&) {
    throw CodecError("PIZ decompression is not built");
}
__attribute__((weak)) std::vector<unsigned char> compress_piz(std::span<const unsigned char>,
                                                              std::span<const Channel>, const BlockShape&) {
    throw CodecError("PIZ compression is not built");
}
__attribute__((weak)) void decompress_pxr24(std::span<const unsigned char>, std::span<unsigned char>,
                                            std::span<const Channel>, const BlockShape&) {
    throw CodecError("PXR24 decompression is not built");
}
__attribute__((weak)) void decompress_b44(std::span<const unsigned char>, std::span<unsigned char>,
                                          std::span<const Channel>, const BlockShape&) {
    throw CodecError("B44 decompression is not built");
}

}  // namespace hdrtone::io::exr
