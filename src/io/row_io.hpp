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
#include <memory>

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
};

}  // namespace hdrtone::io
