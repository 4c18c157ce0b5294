// SPDX-License-Identifier: MIT
#pragma once
// Reading and writing images a band of rows at a time, for streaming pointwise and global
// operators file to file in constant memory (issue 16). A format that can stream gives its
// Format table entry a row reader and/or a row writer factory; the whole-image write of such a
// format goes through the same row writer, so both paths give the same bytes by construction.
//
//   auto reader = open_row_reader(path, options);   // nullptr: this file cannot be streamed
//   auto writer = format.row_writer(setup);
//   Image band;
//   while (reader->read_rows(band, 64) > 0) writer->write_rows(band);
//   WriteReport report = writer->finish();

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hdrtone/image.hpp"
#include "hdrtone/io.hpp"

namespace hdrtone::io {

// What a row writer is told before the first row.
struct RowWriterSetup {
    int width = 0;
    int height = 0;
    const WriteOptions* options = nullptr;
    ByteSink* out = nullptr;
    // The largest value of the whole image (finite values only), known from the statistics pass:
    // the assignment's HDR PPM writes its #MAX= before any row. Formats that do not need it
    // ignore it.
    double max_value = 0;
};

class RowWriter {
public:
    virtual ~RowWriter() = default;
    // The next rows.height() rows of the image, top to bottom; rows.width() is the image's
    // width. Values as write_image receives them (non-finite ones are the writer's to handle
    // as write_image does).
    virtual void write_rows(const Image& rows) = 0;
    // After the last row: trailers (PNG's last IDAT and IEND, ...). Returns what the
    // whole-image write would have reported (clipped values, warnings).
    virtual WriteReport finish() = 0;
};

class RowReader {
public:
    virtual ~RowReader() = default;
    virtual int width() const = 0;
    virtual int height() const = 0;
    // Replaces `band` with the next rows (at most max_rows, at least one while rows remain),
    // decoded as read_image would decode them (same values, input encoding applied); returns
    // the number of rows read, 0 after the last. Errors as read_image's, naming the file.
    virtual int read_rows(Image& band, int max_rows) = 0;
    // What read_image would report besides the pixels (available after construction;
    // warnings complete after the last row).
    virtual const FileInfo& info() const = 0;
    virtual const std::vector<std::string>& warnings() const = 0;
    // True when the file stores one channel (R = G = B in every row): a PFM "Pf", an EXR Y.
    virtual bool grey() const { return false; }
};

// The atomic output file of write_image (files.cpp) as a sink that row writers of bottom-up
// formats (PFM, BMP) can also write at an offset of.
class OutputSink : public ByteSink {
public:
    // False when the target is written through (a FIFO, /dev/stdout): no write_at.
    virtual bool seekable() const = 0;
    // Writes `bytes` at `offset` from the start of the file (past the end: the gap is zeros),
    // then goes on appending at the end of what was written.
    virtual void write_at(std::uint64_t offset, std::span<const unsigned char> bytes) = 0;
    // Renames the temporary file over the target; destroyed without it, nothing is left.
    virtual void commit() = 0;
};
std::unique_ptr<OutputSink> open_output(const std::filesystem::path& target);

using FilePtr = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;
// A file opened for a row reader: its size and its first `head_bytes` bytes (fewer when it is
// shorter), the stream left after them; nullopt when it cannot be opened.
struct RowFile {
    FilePtr file{nullptr, &std::fclose};
    std::uint64_t size = 0;
    std::vector<unsigned char> head;
};
std::optional<RowFile> open_row_file(const std::filesystem::path& path, std::size_t head_bytes);

// The row reader of a regular file whose format (sniffed from its first bytes) reads in rows;
// nullptr when it cannot be streamed (no row reader, an orientation or variant the row reader
// does not take, a header it cannot parse: read_image then gives the file's errors).
std::unique_ptr<RowReader> open_row_reader(const std::filesystem::path& path, const ReadOptions& options);

// pfm.cpp, rgbe_read.cpp, rgbe_write.cpp, netpbm_write.cpp: the formats' row readers and
// writers, for the format table. A writer factory returns nullptr when it cannot write to
// setup.out (PFM and BMP need a seekable OutputSink).
std::unique_ptr<RowReader> pfm_row_reader(const std::filesystem::path& path, const ReadOptions& options);
std::unique_ptr<RowWriter> pfm_row_writer(const RowWriterSetup& setup);
std::unique_ptr<RowReader> rgbe_row_reader(const std::filesystem::path& path, const ReadOptions& options);
std::unique_ptr<RowWriter> rgbe_row_writer(const RowWriterSetup& setup);
std::unique_ptr<RowWriter> netpbm_row_writer(const RowWriterSetup& setup);
// netpbm_read.cpp: binary HDR PPM (P5, P6 with #MAX=) only.
std::unique_ptr<RowReader> netpbm_row_reader(const std::filesystem::path& path, const ReadOptions& options);
// exr_rows.cpp, exr_write.cpp: single-part scanline OpenEXR files without a part or window
// asked for, neither luminance/chroma nor subsampled; any compression read_image reads.
std::unique_ptr<RowReader> exr_row_reader(const std::filesystem::path& path, const ReadOptions& options);
std::unique_ptr<RowWriter> exr_row_writer(const RowWriterSetup& setup);
// Whether netpbm_row_writer needs RowWriterSetup::max_value (the HDR PPM's #MAX=).
bool netpbm_needs_max(const WriteOptions& options);

// Writes a whole image through a row writer, in bands of rows: the whole-image writers of the
// streaming formats, so both paths give the same bytes by construction.
WriteReport write_through_rows(const Image& image, RowWriter& writer);

}  // namespace hdrtone::io
