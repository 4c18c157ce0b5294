// SPDX-License-Identifier: MIT
#pragma once
// The readers and writers of every format, one source file each, collected in the format
// table (format_table.cpp).

#include <span>
#include <string>

#include "hdrtone/io.hpp"

namespace hdrtone::io {

// netpbm_read.cpp, netpbm_write.cpp: P1-P6 and the assignment's HDR PPM.
bool sniff_netpbm(std::span<const unsigned char> head);
LoadedImage read_netpbm(std::span<const unsigned char> bytes, const std::string& path,
                        const ReadOptions& options);
WriteReport write_netpbm(const Image& image, const WriteOptions& options, ByteSink& out);

// png_read.cpp, png_write.cpp: PNG, read in every colour type and depth, written as 8/16-bit RGB.
bool sniff_png(std::span<const unsigned char> head);
LoadedImage read_png(std::span<const unsigned char> bytes, const std::string& path,
                     const ReadOptions& options);
WriteReport write_png(const Image& image, const WriteOptions& options, ByteSink& out);

}  // namespace hdrtone::io
