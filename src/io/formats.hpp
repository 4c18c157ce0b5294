// SPDX-License-Identifier: MIT
#pragma once
// The readers and writers of every format, one source file each, collected in the format
// table (format_table.cpp).

#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "hdrtone/io.hpp"

namespace hdrtone::io {

// netpbm_read.cpp, netpbm_write.cpp: P1-P6 and the assignment's HDR PPM.
bool sniff_netpbm(std::span<const unsigned char> head);
LoadedImage read_netpbm(std::span<const unsigned char> bytes, const std::string& path,
                        const ReadOptions& options);
// The same from a big plain (P2, P3) file, parsed in blocks without holding the file whole;
// nullopt for anything else or on any problem, and the caller takes the general path.
std::optional<LoadedImage> read_netpbm_file(const std::filesystem::path& path, const ReadOptions& options);
WriteReport write_netpbm(const Image& image, const WriteOptions& options, ByteSink& out);

// rgbe_read.cpp, rgbe_write.cpp: Radiance RGBE (.hdr, .pic).
bool sniff_rgbe(std::span<const unsigned char> head);
LoadedImage read_rgbe(std::span<const unsigned char> bytes, const std::string& path,
                      const ReadOptions& options);
WriteReport write_rgbe(const Image& image, const WriteOptions& options, ByteSink& out);

// pfm.cpp: Portable Float Map.
bool sniff_pfm(std::span<const unsigned char> head);
LoadedImage read_pfm(std::span<const unsigned char> bytes, const std::string& path,
                     const ReadOptions& options);
// The same from a file, reading the raster straight into the image (no copy of the file in
// memory); nullopt when the file is anything but a well-formed RGB PFM of exactly its size,
// and the caller then takes the general path, which gives the errors and warnings.
std::optional<LoadedImage> read_pfm_file(const std::filesystem::path& path, const ReadOptions& options);
WriteReport write_pfm(const Image& image, const WriteOptions& options, ByteSink& out);

// bmp.cpp: Windows BMP (LDR).
bool sniff_bmp(std::span<const unsigned char> head);
LoadedImage read_bmp(std::span<const unsigned char> bytes, const std::string& path,
                     const ReadOptions& options);
WriteReport write_bmp(const Image& image, const WriteOptions& options, ByteSink& out);

// png_read.cpp, png_write.cpp: PNG, read in every colour type and depth, written as 8/16-bit RGB.
bool sniff_png(std::span<const unsigned char> head);
// nullopt when bytes are not a PNG or not of bit depth 8; errors as read_png.
std::optional<LdrCodes> read_png_codes(std::span<const unsigned char> bytes, const std::string& path,
                                       const ReadOptions& options);
LoadedImage read_png(std::span<const unsigned char> bytes, const std::string& path,
                     const ReadOptions& options);
WriteReport write_png(const Image& image, const WriteOptions& options, ByteSink& out);

}  // namespace hdrtone::io
