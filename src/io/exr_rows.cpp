// SPDX-License-Identifier: MIT
// The OpenEXR row reader: single-part scanline files, read a band at a time. The header, the
// offset table and every chunk header are checked up front by the whole-image reader's own
// plan_read (so a file it would refuse is left to it, which words the error); then each band's
// chunks are read with pread and decoded in parallel by the same decode_chunk. Memory: the
// band, the chunk that straddles the band's end, and one compressed and one decoded chunk per
// thread; the offset table itself (8 bytes per chunk).

#include <unistd.h>

#include <algorithm>
#include <cstring>

#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"
#include "io/exr_plan.hpp"
#include "io/formats.hpp"
#include "io/row_io.hpp"

namespace hdrtone::io {

namespace {

using namespace exr;

// Reads exactly `n` bytes at `offset`; false on a short read or an error.
bool read_at(int fd, std::uint64_t offset, unsigned char* out, std::size_t n) {
    while (n > 0) {
        const ssize_t got = ::pread(fd, out, n, static_cast<off_t>(offset));
        if (got <= 0) return false;
        out += got;
        offset += static_cast<std::uint64_t>(got);
        n -= static_cast<std::size_t>(got);
    }
    return true;
}

class ExrRowReader final : public RowReader {
  public:
    ExrRowReader(RowFile file, ReadPlan plan, const std::string& path, const ReadOptions& options)
        : file_(std::move(file)),
          plan_(std::move(plan)),
          path_(path),
          options_(options),
          info_(read_info(plan_)) {
        lines_ = lines_per_block(plan_.compression);
        Image none;
        finish_rows(none, plan_, path_, options_, &warnings_);  // the chromaticities' warning, once
    }
    int width() const override { return plan_.width; }
    int height() const override { return plan_.height; }
    const FileInfo& info() const override { return info_; }
    const std::vector<std::string>& warnings() const override { return warnings_; }
    bool grey() const override { return !plan_.has_rgb && !plan_.yc; }

    int read_rows(Image& band, int max_rows) override {
        const int w = plan_.width, h = plan_.height;
        const int rows = std::min(max_rows, h - next_);
        if (rows <= 0) return 0;
        fresh(band, rows);
        const std::size_t row_bytes = 3 * sizeof(float) * static_cast<std::size_t>(w);
        for (int filled = 0; filled < rows;) {
            if (next_ >= carry_y0_ && next_ < carry_y0_ + carry_.height()) {
                const int n = std::min(rows - filled, carry_y0_ + carry_.height() - next_);
                std::memcpy(band.row(filled).data(), carry_.row(next_ - carry_y0_).data(),
                            n * row_bytes);
                filled += n;
                next_ += n;
                continue;
            }
            // next_ starts a chunk: the chunks that fit in the band are decoded into it, the one
            // that straddles its end (if any) into the carry, all at once.
            const std::size_t first = static_cast<std::size_t>(next_ / lines_);
            const int end = next_ + rows - filled;
            std::size_t direct = 0;
            while (first + direct < plan_.chunks.size() && chunk_end(first + direct) <= end)
                ++direct;
            const int direct_end = direct ? chunk_end(first + direct - 1) : next_;
            const bool straddles = direct_end < end;
            if (straddles) {
                fresh(carry_, chunk_end(first + direct) - direct_end);
                carry_y0_ = direct_end;
            }
            decode(first, direct + (straddles ? 1 : 0), [&](std::size_t i) {
                return i < first + direct ? std::pair{band.row(filled).data(), next_}
                                          : std::pair{carry_.values().data(), carry_y0_};
            });
            filled += direct_end - next_;
            next_ = direct_end;
        }
        finish_rows(band, plan_, path_, options_, nullptr);
        return rows;
    }

  private:
    // Last line (exclusive, from the data window's top) of chunk i.
    int chunk_end(std::size_t i) const {
        const Chunk& c = plan_.chunks[i];
        return c.shape.y0 - plan_.part().data_window.y_min + c.shape.height;
    }

    // `image` as `rows` rows, zero when the blocks do not write every value.
    void fresh(Image& image, int rows) const {
        if (image.width() != plan_.width || image.height() != rows) {
            image = plan_.every_value ? Image(plan_.width, rows, Image::Uninitialized{})
                                      : Image(plan_.width, rows);
        } else if (!plan_.every_value) {
            std::fill(image.values().begin(), image.values().end(), 0.0f);
        }
    }

    // Decodes chunks first .. first + count - 1 in parallel; target(i) gives the rows chunk i
    // goes to and their first line. The lowest failing chunk's error is thrown, as read_exr does.
    template <typename Target>
    void decode(std::size_t first, std::size_t count, Target target) {
        std::vector<std::optional<std::string>> errors(count);
        std::vector<bool> unread(count, false);
        const int fd = ::fileno(file_.file.get());
        parallel_for(static_cast<int>(count), [&](int j) {
            const std::size_t i = first + static_cast<std::size_t>(j);
            const Chunk& c = plan_.chunks[i];
            thread_local std::vector<unsigned char> packed;
            try {
                if (packed.size() < c.size) packed.resize(c.size);
            } catch (const std::bad_alloc&) {
                errors[static_cast<std::size_t>(j)] = "out of memory";
                return;
            }
            if (!read_at(fd, c.data, packed.data(), c.size)) {
                unread[static_cast<std::size_t>(j)] = true;
                return;
            }
            const auto [rows, y_origin] = target(i);
            errors[static_cast<std::size_t>(j)] =
                decode_chunk(plan_, c, std::span(packed.data(), c.size), rows, y_origin);
        });
        for (std::size_t j = 0; j < count; ++j) {
            const std::size_t i = first + j;
            if (unread[j])
                throw Error(path_, "cannot read chunk " + std::to_string(i) +
                                       " (the file changed while it was read?)");
            if (errors[j])
                throw Error(path_, FilePosition{plan_.chunks[i].at, 0},
                            block_error(plan_, i, *errors[j]));
        }
    }

    RowFile file_;
    ReadPlan plan_;
    std::string path_;
    ReadOptions options_;
    FileInfo info_;
    std::vector<std::string> warnings_;
    int lines_ = 1;
    int next_ = 0;
    Image carry_;  // the decoded rows of the chunk that straddled the last band's end
    int carry_y0_ = 0;
};

}  // namespace

std::unique_ptr<RowReader> exr_row_reader(const std::filesystem::path& path,
                                          const ReadOptions& options) {
    // What the row reader leaves to read_exr: a part or window asked for, and (below) tiled and
    // multi-part files, luminance/chroma and subsampled channels (their reconstruction reads
    // neighbouring rows and columns).
    if (!options.exr.part.empty() || options.exr.display_window) return nullptr;
    constexpr std::size_t head_bytes = 1 << 20;
    std::optional<RowFile> f = open_row_file(path, head_bytes);
    if (!f) return nullptr;
    const std::string name = path.string();
    const int fd = ::fileno(f->file.get());
    std::vector<unsigned char> buffer;
    try {
        // The header must lie in the head; the offset table and chunk headers are read from it
        // when they do, else with pread.
        const std::vector<unsigned char>& head = f->head;
        const Input in(head, name, options);
        ReadPlan plan = plan_read(in, f->size,
                                  [&](std::uint64_t offset, std::size_t n) -> const unsigned char* {
                                      if (offset + n <= head.size()) return head.data() + offset;
                                      buffer.resize(n);
                                      if (!read_at(fd, offset, buffer.data(), n))
                                          throw Error(name, "cannot read");
                                      return buffer.data();
                                  });
        if (plan.header.multipart || plan.part().tiled || plan.yc || plan.subsampled)
            return nullptr;
        std::vector<unsigned char>().swap(f->head);  // not needed past the header
        return std::make_unique<ExrRowReader>(std::move(*f), std::move(plan), name, options);
    } catch (const Error&) {
        return nullptr;
    }
}

}  // namespace hdrtone::io
