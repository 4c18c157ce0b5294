// SPDX-License-Identifier: MIT
#pragma once
// Reading and writing image files. Reading chooses the format by content (magic bytes);
// writing chooses it by the file name's extension or by an explicit format name.
//
//   hdrtone::Image img = hdrtone::read_image("scene.ppm").image;
//   hdrtone::write_image("scene_out.ppm", img);                       // HDR PPM, #MAX=, c = 2^30
//   hdrtone::write_image("display.ppm", img, {.range = hdrtone::Range::ldr});  // c = 255
//
// Errors are reported as hdrtone::Error naming the file and the byte (and line, for text).
// Writes are atomic: a temporary file in the target folder is renamed over the target only
// when everything was written, so a failure never leaves a partial or clobbered file. The
// temporary file is named .hdrtone-XXXXXXXX.tmp; a symbolic link is followed and its target
// replaced (the link stays a link, the target keeps its permission bits); a target that is not
// a regular file (a FIFO, /dev/null, /dev/stdout) is written through, without a temporary file.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hdrtone/image.hpp"

namespace hdrtone {

// How the code values of LDR files (8/16-bit netpbm without #MAX, BMP, PNG) are turned into
// linear values: taken as they are (value / max), or decoded with the sRGB EOTF.
enum class InputEncoding { linear, srgb };

// OpenEXR reading: which part, which layer, which window.
struct ExrReadOptions {
    // "": the first part holding R, G, B or Y channels; else a part number (0-based) or name.
    std::string part;
    // "": the base layer (channels named R, G, B, Y, RY, BY); else a layer name such as
    // "ViewLayer.Combined" (channels "ViewLayer.Combined.R", ...).
    std::string layer;
    // false: the image is the data window; true: the display window, zero outside the data.
    bool display_window = false;
};

struct ReadOptions {
    // Files claiming more pixels than this are rejected before anything is allocated.
    std::uint64_t max_pixels = std::uint64_t{1} << 28;
    // Files whose width * height * bytes_per_pixel exceeds max_memory (bytes; 0: no limit) are
    // rejected before anything is allocated. bytes_per_pixel is what the caller's whole
    // operation needs per pixel (12 for the decoded image alone; see tone_map_bytes_per_pixel).
    std::uint64_t max_memory = 0;
    std::uint64_t bytes_per_pixel = 3 * sizeof(float);
    InputEncoding input_encoding = InputEncoding::linear;
    // Files that declare their primaries (OpenEXR `chromaticities`, Radiance `PRIMARIES=`) are
    // converted to linear Rec. 709 / D65 unless this is set.
    bool keep_primaries = false;
    ExrReadOptions exr;
};

// What a reader found in the file besides the pixels, for `hdrtone info`.
struct FileInfo {
    std::string format;  // name in the format table, e.g. "ppm"
    std::vector<std::pair<std::string, std::string>> fields;  // header fields as read, in order
    // Set by readers of LDR files: values are stored code / max, and decode_image applies
    // ReadOptions::input_encoding to them (in one place for every LDR format).
    bool ldr = false;
    // PFM: |scale| from the header (its sign gave the byte order); 0 for other formats.
    double pfm_scale = 0;
};

struct LoadedImage {
    Image image;
    FileInfo info;
    std::vector<std::string> warnings;
};

// Whether the values written are scene values (kept, for HDR formats) or display values
// (clamped to [0, 1] and quantised, for LDR outputs).
enum class Range { hdr, ldr };

// OpenEXR writing: scanline files of one part, R, G, B channels.
struct ExrWriteOptions {
    enum class Compression { none, rle, zips, zip, piz } compression = Compression::zip;
    enum class PixelType { half, float32 } type = PixelType::half;  // half: round to nearest even
};

// netpbm writing.
struct NetpbmWriteOptions {
    bool binary = false;  // P6 instead of P3
    // HDR PPM colour resolution c, 1 .. 2^63 - 1; 0 means the default: 2^30 for P3, 65535 for P6.
    std::uint64_t resolution = 0;
};

// PNG writing.
struct PngWriteOptions {
    int bits = 8;  // bits per sample, 8 or 16 (grey or few-colour images may be stored
                   // losslessly as greyscale or palette, in fewer bits)
};

// Each format reads its own member; the others are ignored.
struct WriteOptions {
    Range range = Range::hdr;
    std::string format;  // empty: from the file name's extension
    NetpbmWriteOptions netpbm;
    PngWriteOptions png;
    ExrWriteOptions exr;
};

struct WriteReport {
    std::uint64_t clipped = 0;  // values outside [0, 1] clamped for an LDR output
    std::vector<std::string> warnings;
};

// Receives the bytes of a file being written.
class ByteSink {
public:
    virtual ~ByteSink() = default;
    virtual void write(std::span<const unsigned char> bytes) = 0;
};

struct ParamSpec;
namespace io {
class RowReader;
class RowWriter;
struct RowWriterSetup;
}  // namespace io

// One entry of the format table. Every capability but the name and the sniffer is optional: a
// read-only format has no write, a write-only one no read.
struct Format {
    std::string_view name;
    std::string_view description;
    std::span<const std::string_view> extensions;  // lower case, with the dot: ".ppm"
    // True when the first bytes of a file (all of it when shorter than 64 bytes) are this format.
    bool (*sniff)(std::span<const unsigned char> head) = nullptr;
    LoadedImage (*read)(std::span<const unsigned char> bytes, const std::string& path,
                        const ReadOptions& options) = nullptr;
    WriteReport (*write)(const Image& image, const WriteOptions& options, ByteSink& out) = nullptr;
    // A faster whole-file path (e.g. reading the raster straight into the image, without a copy
    // of the file in memory); nullopt when it does not apply, and read() takes over (it words
    // the errors).
    std::optional<LoadedImage> (*read_file)(const std::filesystem::path& path, const ReadOptions& options) = nullptr;
    // The header only, for `hdrtone info` on files too big to decode; null: info decodes.
    FileInfo (*read_info)(std::span<const unsigned char> bytes, const std::string& path,
                          const ReadOptions& options) = nullptr;
    // The format's own read options (ReadOptions members, text ones read by the command line)
    // and write options (WriteOptions members), for the command line.
    std::span<const ParamSpec> read_params;
    std::span<const ParamSpec> write_params;
    bool ldr = false;  // stores display values only (8/16-bit codes): PNG, BMP
    // Streaming (src/io/row_io.hpp): a reader of a file in bands of rows (nullptr when this file
    // cannot be), a writer of rows (nullptr when it cannot write to the sink), and whether the
    // writer needs the largest value of the image before the first row (HDR PPM's #MAX=).
    std::unique_ptr<io::RowReader> (*row_reader)(const std::filesystem::path& path, const ReadOptions& options) = nullptr;
    std::unique_ptr<io::RowWriter> (*row_writer)(const io::RowWriterSetup& setup) = nullptr;
    bool (*row_writer_needs_max)(const WriteOptions& options) = nullptr;

    bool can_read() const { return read != nullptr; }
    bool can_write() const { return write != nullptr; }
};

std::span<const Format> formats();
const Format* find_format(std::string_view name);
// The format that writes files with this name's extension; throws UsageError naming the
// extensions of the formats that can be written when there is none.
const Format& format_for_path(const std::filesystem::path& path);

// The 8-bit code values of an LDR file, as scoring reads them (TMQI works on code values): no
// float image is made, which on a 2 Mpx PNG saves writing 25 MB of fresh memory.
struct LdrCodes {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  // R, G, B per pixel, row-major, top row first
    FileInfo info;
    std::vector<std::string> warnings;
};
// A PNG of bit depth 8 (any colour type, Adam7 or not; alpha dropped) read as code values;
// nullopt for any other file (read it with read_image). Errors as read_image.
std::optional<LdrCodes> read_8bit_codes(const std::filesystem::path& path, const ReadOptions& options = {});

// Files. "path" in errors is the path as given.
LoadedImage read_image(const std::filesystem::path& path, const ReadOptions& options = {});
WriteReport write_image(const std::filesystem::path& path, const Image& image,
                        const WriteOptions& options = {});
// Any bytes (a preset, a page) to a file through the same atomic writer as write_image:
// temporary file and rename, links followed, FIFOs and devices written through. Errors as
// write_image's.
void write_file(const std::filesystem::path& path, std::span<const unsigned char> bytes);
// Unlinks the temporary files of the writes in progress. Async-signal-safe: for a tool's
// SIGINT/SIGTERM/SIGHUP handler (the library installs no handler itself).
void remove_temporary_files() noexcept;

// In memory. `name` is what errors call the data (a file name, or "<stdin>").
LoadedImage decode_image(std::span<const unsigned char> bytes, const std::string& name,
                         const ReadOptions& options = {});
std::vector<unsigned char> encode_image(const Image& image, const Format& format,
                                        const WriteOptions& options = {},
                                        WriteReport* report = nullptr);

// The whole content of a file, read with one read of its known size. A file of unknown size (a
// pipe, a device such as /dev/zero) is refused once it gives more than max_bytes (0: no limit;
// read_image passes ReadOptions::max_memory).
std::vector<unsigned char> read_file(const std::filesystem::path& path, std::uint64_t max_bytes = 0);
// Appends what is left in `f` to `bytes`, refused as read_file past max_bytes; errors name `name`.
void read_stream(std::FILE* f, const std::string& name, std::uint64_t max_bytes,
                 std::vector<unsigned char>& bytes);

}  // namespace hdrtone
