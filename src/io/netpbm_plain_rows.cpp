// SPDX-License-Identifier: MIT
// Plain netpbm rasters (P3, P2; the assignment's HDR P3 with #MAX=) a band of rows at a time:
// the text is read in blocks, a band's samples are found and parsed by the exact code of
// read_netpbm (netpbm_plain.cpp), and the errors are read_netpbm's, in its order: "too few
// samples" (the whole raster counted) before a bad sample, a bad sample before "too many".
// So when a sample is bad, the rest of the file is counted before the error is reported.

#include <algorithm>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hdrtone/error.hpp"
#include "io/decimal.hpp"
#include "io/netpbm.hpp"
#include "io/row_io.hpp"

namespace hdrtone::io {

using namespace netpbm;

namespace {

constexpr std::size_t block_bytes = std::size_t{1} << 20;

class PlainRowReader final : public BasicRowReader {
public:
    PlainRowReader(RowFile f, const Header& h, const std::string& path, const ReadOptions& options)
        : file_(std::move(f.file)), h_(h), path_(path), options_(options), size_(f.size) {
        lines_ = static_cast<std::uint64_t>(std::count(f.head.begin(), f.head.begin() + static_cast<std::ptrdiff_t>(h.raster), '\n'));
        buffer_.assign(f.head.begin() + static_cast<std::ptrdiff_t>(h.raster), f.head.end());
        end_ = buffer_.size();
        base_ = h.raster;
        channels_per_sample_ = h.kind == '3' ? 1 : 3;
        row_samples_ = h.width * (h.kind == '3' ? 3 : 1);
        count_ = row_samples_ * h.height;
        scale_ = h.max.value_or(1.0) / static_cast<double>(h.maxval);
        clamp_ = h.max && *h.max > static_cast<double>(std::numeric_limits<float>::max());
        width_ = static_cast<int>(h.width);
        height_ = static_cast<int>(h.height);
        LoadedImage described;
        describe(h_, described);
        describe_input_encoding(described.info, options_);
        info_ = std::move(described.info);
    }

    int read_rows(Image& band, int max_rows) override {
        const int rows = std::min(max_rows, height() - next_row_);
        if (rows <= 0) return 0;
        if (band.width() != width() || band.height() != rows) band = Image(width(), rows, Image::Uninitialized{});
        const std::uint64_t n = row_samples_ * static_cast<std::uint64_t>(rows);
        const std::optional<std::size_t> stop = find_tokens(n);
        if (!stop) too_few(next_sample_ + tokens_left());
        // Clean text (digits and whitespace: a good file) by the fast code of decimal.hpp, as
        // read_netpbm reads it; anything else, or what it gives up on, by the exact code.
        const unsigned char* d = buffer_.data();
        const bool fast = scan_decimals({d + pos_, *stop - pos_}).clean &&
                          parse_clean_samples(d + pos_, d + *stop, d + end_, 0, n, h_.maxval, scale_,
                                              band.values().data(), channels_per_sample_);
        if (auto e = fast ? std::nullopt
                          : parse_plain_exact(d, pos_, *stop, next_sample_, next_sample_ + n, h_,
                                              band.values().data(), scale_, channels_per_sample_)) {
            const std::uint64_t at = base_ + e->first, line = line_at(e->first);
            // read_netpbm counts the whole raster first.
            const std::uint64_t found = next_sample_ + tokens_left();
            if (found < count_) too_few(found);
            fail(at, line, e->second);
        }
        pos_ = *stop;
        next_sample_ += n;
        next_row_ += rows;
        if (clamp_) overflowed_ += clamp_infinities(band.values());
        if (info_.ldr) decode_ldr_rows(band, options_);
        if (next_row_ == height()) {
            if (const std::optional<std::size_t> more = find_tokens(1))
                fail(base_ + token_start(*more), line_at(token_start(*more)),
                     "too many samples: the image has " + std::to_string(count_) + " but more follow");
            if (overflowed_ > 0) warnings_.push_back(overflow_warning(path_, overflowed_, "#MAX=" + h_.max_text));
        }
        return rows;
    }

private:
    [[noreturn]] void fail(std::uint64_t offset, std::uint64_t line, const std::string& message) const {
        throw Error(path_, FilePosition{offset, line}, message);
    }
    std::uint64_t line_at(std::size_t at) const {
        return 1 + lines_ + static_cast<std::uint64_t>(std::count(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    }
    // Where the token that ends at `stop` begins.
    std::size_t token_start(std::size_t stop) const {
        while (stop > pos_ && !is_space(buffer_[stop - 1])) --stop;
        return stop;
    }
    bool at_eof() const { return base_ + end_ >= size_; }

    // More of the file after what the buffer holds, keeping it from pos_ on.
    void load_more() {
        if (pos_ > 0) {
            lines_ += static_cast<std::uint64_t>(std::count(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(pos_), '\n'));
            std::copy(buffer_.begin() + static_cast<std::ptrdiff_t>(pos_), buffer_.begin() + static_cast<std::ptrdiff_t>(end_), buffer_.begin());
            base_ += pos_;
            end_ -= pos_;
            pos_ = 0;
        }
        if (buffer_.size() < end_ + block_bytes) buffer_.resize(end_ + block_bytes);
        const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(block_bytes, size_ - (base_ + end_)));
        if (std::fread(buffer_.data() + end_, 1, want, file_.get()) != want)
            throw Error(path_, "cannot read the raster (the file changed while it was read?)");
        end_ += want;
    }

    // The buffer offset just past the n-th token from pos_ (read as needed); nullopt when the
    // file ends first.
    std::optional<std::size_t> find_tokens(std::uint64_t n) {
        std::size_t i = pos_;
        std::uint64_t found = 0;
        for (;;) {
            while (found < n) {
                while (i < end_ && is_space(buffer_[i])) ++i;
                if (i == end_) break;
                const std::size_t start = i;
                while (i < end_ && !is_space(buffer_[i])) ++i;
                if (i == end_ && !at_eof()) {  // the token may go on
                    i = start;
                    break;
                }
                ++found;
            }
            if (found == n) return i;
            if (at_eof()) return std::nullopt;
            const std::size_t shift = pos_;
            load_more();
            i -= shift;
        }
    }

    // The tokens from pos_ to the end of the file, read and dropped a block at a time; the
    // newlines are counted too (lines_ then covers the whole file).
    std::uint64_t tokens_left() {
        std::uint64_t tokens = 0;
        bool in_token = false;
        for (;;) {
            for (std::size_t i = pos_; i < end_; ++i) {
                const bool space = is_space(buffer_[i]);
                tokens += !space && !in_token;
                in_token = !space;
            }
            pos_ = end_;
            if (at_eof()) break;
            load_more();
        }
        lines_ += static_cast<std::uint64_t>(std::count(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(end_), '\n'));
        base_ += end_;
        pos_ = end_ = 0;
        return tokens;
    }

    // After tokens_left(): lines_ counts the newlines of the whole file.
    [[noreturn]] void too_few(std::uint64_t found) const {
        fail(size_, 1 + lines_, "too few samples: expected " + std::to_string(count_) + ", found " + std::to_string(found) +
                                    " (end of file at " + sample_place(h_, found, channels_per_sample_) + ")");
    }

    FilePtr file_;
    Header h_;
    std::string path_;
    ReadOptions options_;
    std::uint64_t size_;
    // Bytes [base_, base_ + end_) of the file; pos_: the next one to parse.
    std::vector<unsigned char> buffer_;
    std::size_t pos_ = 0, end_ = 0;
    std::uint64_t base_ = 0;
    std::uint64_t lines_ = 0;  // newlines before base_
    int channels_per_sample_ = 1;
    std::uint64_t row_samples_ = 0, count_ = 0, next_sample_ = 0;
    double scale_ = 1;
    bool clamp_ = false;
    std::uint64_t overflowed_ = 0;
    int next_row_ = 0;
};

}  // namespace

std::unique_ptr<RowReader> netpbm::plain_row_reader(RowFile f, const Header& h, const std::string& path,
                                                    const ReadOptions& options) {
    // read_netpbm's first check (the bytes can hold the samples), worded there.
    const std::uint64_t samples = h.width * h.height * (h.kind == '3' ? 3 : 1);
    if (f.size < h.raster || samples > (f.size - h.raster + 1) / 2) return nullptr;
    return std::make_unique<PlainRowReader>(std::move(f), h, path, options);
}

}  // namespace hdrtone::io
