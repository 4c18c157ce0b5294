// SPDX-License-Identifier: MIT
#pragma once
// Tone mapping file to file in bands of rows (issue 16): for pointwise and global operators
// (splits() in registry.hpp), inputs whose format reads in rows and outputs whose format writes
// in rows. Statistics passes over the file, then rows in, rows out: the memory needed depends
// on the width only, never on the height, and the output has the bytes the in-memory path
// (read_image, tone_map, write_image) writes.
//
//   if (auto done = hdrtone::tone_map_file(op, values, "big.hdr", "big.ppm", read, write)) ...
//   else  /* not streamable: read_image + tone_map + write_image */

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hdrtone/io.hpp"
#include "hdrtone/registry.hpp"

namespace hdrtone {

struct StreamResult {
    int width = 0, height = 0;
    FileInfo info;                          // as read_image reports it
    std::vector<std::string> read_warnings; // as LoadedImage::warnings
    ToneMapReport report;                   // as tone_map's
    WriteReport write;                      // as write_image's
    int passes = 0;                         // reads of the input file
};

// Rows per band for images `width` pixels wide: a multiple of stats_band_rows(width) of about
// 256k pixels (3 MiB of floats).
int stream_band_rows(int width);
// An upper estimate of what the streamed path allocates for an image `width` wide, in bytes:
// the band and its copies in the readers and writers (see tone_map_file).
std::uint64_t stream_bytes(int width);

// Streams `in` to `out` through `op` with `values` when it can; nullopt (nothing read past the
// header, nothing written) when it cannot, and the caller takes the in-memory path, which also
// words the errors of files the row readers leave to it. read.max_pixels does not apply (the
// memory does not grow with the image); read.max_memory does, against stream_bytes(width) plus
// the operator's windows of rows (ToneMapPasses::work_bytes: mantiuk08's band-pass stack)
// (nullopt when that is more but the whole image, at read.bytes_per_pixel, fits).
// Errors as read_image's and write_image's; a failed run leaves no output file.
std::optional<StreamResult> tone_map_file(const OperatorSpec& op, const ParamValues& values,
                                          const std::filesystem::path& in, const std::filesystem::path& out,
                                          const ReadOptions& read, const WriteOptions& write);

// `in` rewritten as `out` in bands of rows (hdrtone convert), when both formats stream, as
// tone_map_file does without an operator: the values of read_image, written as write_image
// writes them (non-finite ones as 0, counted). Not for LDR outputs, nor grey inputs (their
// whole-image writers choose grey or palette forms from all the values), else nullopt.
std::optional<StreamResult> convert_file(const std::filesystem::path& in, const std::filesystem::path& out,
                                         const ReadOptions& read, const WriteOptions& write);

}  // namespace hdrtone
