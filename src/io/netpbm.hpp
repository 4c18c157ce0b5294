// SPDX-License-Identifier: MIT
#pragma once
// The netpbm reader's parts, one file per strategy: the header (netpbm_header.cpp), plain
// rasters held in memory (netpbm_plain.cpp), big plain files read in pieces without holding them
// (netpbm_plain_file.cpp), binary rasters (netpbm_binary.cpp); netpbm_read.cpp chooses.

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "io/formats.hpp"
#include "io/input.hpp"
#include "io/row_io.hpp"

namespace hdrtone::io::netpbm {

// Netpbm whitespace: space, tab, CR, LF, VT, FF; a table because the raster loops ask per byte.
constexpr std::array<bool, 256> space_table = [] {
    std::array<bool, 256> t{};
    for (unsigned char c : {' ', '\t', '\r', '\n', '\v', '\f'}) t[c] = true;
    return t;
}();
constexpr bool is_space(unsigned char c) { return space_table[c]; }

struct Header {
    char kind = 0;        // '1' .. '6'
    std::uint64_t width = 0, height = 0;
    std::uint64_t maxval = 1;  // colour resolution c
    std::optional<double> max;  // #MAX=
    std::string max_text;
    std::size_t raster = 0;     // offset of the first raster byte
};

// The header of a P1-P6 file (with #MAX= from its comments); fails through `in`.
Header parse_header(const Input& in);
// "plain RGB (P3)" and the like, and the header fields for `hdrtone info`.
std::string_view variant_name(char kind);
void describe(const Header& h, LoadedImage& result);

// Samples [first, last) of a plain raster from clean text (decimal.hpp), stored once (P3,
// channels_per_sample 1) or three times (P2, 3: grey to RGB), v = s * scale; false when the fast
// path gives up (a number of more than 19 digits, or above maxval).
bool parse_clean_samples(const unsigned char* begin, const unsigned char* end,
                         const unsigned char* readable_end, std::uint64_t first, std::uint64_t last,
                         std::uint64_t maxval, double scale, float* out, int channels_per_sample);
// Samples [index, last) of a plain raster from bytes [from, to) of d, a byte at a time, checking
// everything (at least last - index tokens follow `from`), into out from sample `index` on (see
// channels_per_sample);
// the first problem as (offset in d, message), in the words of read_netpbm.
std::optional<std::pair<std::size_t, std::string>> parse_plain_exact(const unsigned char* d, std::size_t from,
                                                                     std::size_t to, std::uint64_t index,
                                                                     std::uint64_t last, const Header& h, float* out,
                                                                     double scale, int channels_per_sample);
// "pixel (x, y) channel G": where sample i of a plain raster goes.
std::string sample_place(const Header& h, std::uint64_t i, int channels_per_sample);
// The plain raster of P2/P3 held in `in`: count samples into out (see channels_per_sample).
void read_plain_raster(const Input& in, const Header& h, float* out, std::uint64_t count, double scale,
                       int channels_per_sample);
void read_plain_bits(const Input& in, const Header& h, Image& img);
// A big P2/P3 file read in pieces by every thread; false on any problem (the caller then
// reads the file whole, which words the error).
bool read_plain_file(const std::filesystem::path& path, const Header& h, std::uint64_t file_size,
                     float* out, std::uint64_t samples, double scale, int channels_per_sample);

// The row reader of a P2/P3 file whose header `h` was parsed from f.head (h.raster within it);
// nullptr when read_netpbm would reject the file's size (it words that).
std::unique_ptr<RowReader> plain_row_reader(RowFile f, const Header& h, const std::string& path,
                                            const ReadOptions& options);

void check_binary_raster(const Input& in, const Header& h);
// Rows [first_row, first_row + img.height()) of the raster; `in` holds them from h.raster on
// (a row reader's window: h.raster 0 and Input's base at their file offset).
void read_binary(const Input& in, const Header& h, Image& img, double scale, int first_row = 0);

}  // namespace hdrtone::io::netpbm
