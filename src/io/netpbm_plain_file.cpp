// SPDX-License-Identifier: MIT
// Big plain netpbm files, read in pieces by every thread without holding the file whole.

#include <array>
#include <atomic>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hdrtone/parallel.hpp"
#include "io/decimal.hpp"
#include "io/formats.hpp"
#include "io/input.hpp"
#include "io/netpbm.hpp"

namespace hdrtone::io::netpbm {

namespace {

class PlainFile {
public:
    PlainFile(const std::filesystem::path& path, const Header& h, std::uint64_t file_size)
        : path_(path), h_(h), file_size_(file_size),
          pieces_(static_cast<int>((file_size - h.raster + piece_bytes - 1) / piece_bytes)),
          readers_(std::min(thread_limit(), pieces_)) {
        for (int i = 0; i < static_cast<int>(readers_.size()); ++i) idle_.push_back(i);
    }

    bool read(float* out, std::uint64_t count, double scale, int channels_per_sample) {
        std::vector<std::uint64_t> first(pieces_ + 1, 0);
        const bool counted = for_each_piece([&](const Text& t, int k) {
            const DecimalScan scan = scan_decimals({t.begin, t.end});
            first[k + 1] = scan.numbers;
            return scan.clean;
        });
        if (!counted) return false;
        for (int k = 0; k < pieces_; ++k) first[k + 1] += first[k];
        if (first.back() != count) return false;
        return for_each_piece([&](const Text& t, int k) {
            return parse_clean_samples(t.begin, t.end, t.readable_end, first[k], first[k + 1],
                                       h_.maxval, scale, out, channels_per_sample);
        });
    }

private:
    static constexpr std::uint64_t piece_bytes = std::uint64_t{1} << 20;
    // Read past a piece's end for the number that crosses it; a longer one fails the piece.
    static constexpr std::uint64_t slack = 64;

    // The numbers of one piece (those that start in it): [begin, end), of clean text, ending at
    // whitespace or at the end of the file; bytes up to readable_end may be read.
    struct Text {
        const unsigned char *begin, *end, *readable_end;
    };
    struct Reader {
        std::unique_ptr<std::FILE, int (*)(std::FILE*)> file{nullptr, &std::fclose};
        std::vector<unsigned char, detail::DefaultInitAllocator<unsigned char>> buf;
    };

    // Calls fn(text, k) for every piece k, in parallel; false when a read or a call failed.
    template <typename Fn>
    bool for_each_piece(Fn fn) {
        std::atomic<bool> failed{false};
        parallel_for(pieces_, [&](int k) {
            if (failed) return;
            const int r = acquire();
            Text t;
            const bool ok = load(k, readers_[r], t) && fn(t, k);
            release(r);
            if (!ok) failed = true;
        });
        return !failed;
    }

    // Reads piece k with the bytes around it and finds its numbers.
    bool load(int k, Reader& reader, Text& t) const {
        const std::uint64_t start = h_.raster + k * piece_bytes;
        const std::uint64_t stop = std::min(file_size_, start + piece_bytes);
        const std::uint64_t from = k == 0 ? start : start - 1;  // does a number run into it?
        const std::uint64_t to = std::min(file_size_, stop + slack);
        const std::size_t n = to - from;
        if (!reader.file) reader.file.reset(std::fopen(path_.c_str(), "rb"));
        reader.buf.resize(n);
        if (!reader.file || std::fseek(reader.file.get(), static_cast<long>(from), SEEK_SET) != 0 ||
            std::fread(reader.buf.data(), 1, n, reader.file.get()) != n)
            return false;  // the file shrank, or cannot be read: the general path says so
        const unsigned char* d = reader.buf.data();
        auto digit = [](unsigned char c) { return c >= '0' && c <= '9'; };
        std::size_t begin = start - from, end = stop - from;
        if (begin > 0 && digit(d[begin - 1]))  // the end of the previous piece's last number
            while (begin < end && digit(d[begin])) ++begin;
        if (stop < file_size_ && digit(d[end - 1])) {  // this piece's last number goes on
            while (end < n && digit(d[end])) ++end;
            if (end == n ? to < file_size_ : !is_space(d[end])) return false;
        }
        t = {d + begin, d + end, d + n};
        return true;
    }

    // An idle reader. parallel_for runs at most thread_limit() calls at once, so there is one,
    // unless the limit was raised meanwhile: then the call waits for one.
    int acquire() {
        std::unique_lock lock(mutex_);
        released_.wait(lock, [&] { return !idle_.empty(); });
        const int r = idle_.back();
        idle_.pop_back();
        return r;
    }
    void release(int r) {
        {
            std::lock_guard lock(mutex_);
            idle_.push_back(r);
        }
        released_.notify_one();
    }

    const std::filesystem::path& path_;
    const Header& h_;
    const std::uint64_t file_size_;
    const int pieces_;
    std::vector<Reader> readers_;
    std::vector<int> idle_;
    std::mutex mutex_;
    std::condition_variable released_;
};

}  // namespace

bool read_plain_file(const std::filesystem::path& path, const Header& h, std::uint64_t file_size,
                     float* out, std::uint64_t samples, double scale, int channels_per_sample) {
    return PlainFile(path, h, file_size).read(out, samples, scale, channels_per_sample);
}

}  // namespace hdrtone::io::netpbm
