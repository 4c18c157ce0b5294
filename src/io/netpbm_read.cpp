// SPDX-License-Identifier: MIT
// Netpbm reader: P1-P6, with the assignment's extensions (a `#MAX=<real>` header comment and
// colour resolutions up to 2^63 - 1). On load v = s * MAX / c, computed in double.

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

namespace hdrtone::io {

namespace {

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

// Walks the header: tokens separated by whitespace, comments anywhere between and right after
// tokens. Collects #MAX= from the comments.
class HeaderParser {
public:
    HeaderParser(const Input& in, Header& header) : in_(in), h_(header) {}

    void skip_space_and_comments() {
        const auto* d = in_.data();
        while (pos_ < in_.size()) {
            if (is_space(d[pos_])) {
                ++pos_;
            } else if (d[pos_] == '#') {
                std::size_t start = pos_;
                while (pos_ < in_.size() && d[pos_] != '\n' && d[pos_] != '\r') ++pos_;
                comment(start, std::string_view(reinterpret_cast<const char*>(d) + start + 1,
                                                pos_ - start - 1));
            } else {
                return;
            }
        }
    }

    // Reads the next unsigned integer token. `what` names it in errors.
    std::uint64_t number(const char* what, std::uint64_t max_allowed) {
        skip_space_and_comments();
        const auto* d = in_.data();
        std::size_t start = pos_;
        while (pos_ < in_.size() && !is_space(d[pos_]) && d[pos_] != '#') ++pos_;
        std::string_view token(reinterpret_cast<const char*>(d) + start, pos_ - start);
        if (token.empty()) in_.fail_text(start, std::string("expected ") + what + ", got end of file");
        std::uint64_t value = 0;
        auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (ec == std::errc::result_out_of_range ||
            (ec == std::errc() && end == token.data() + token.size() && value > max_allowed)) {
            in_.fail_text(start, std::string(what) + " " + quote(token) + " is too large (at most " +
                                     std::to_string(max_allowed) + ")");
        }
        if (ec != std::errc() || end != token.data() + token.size()) {
            in_.fail_text(start, std::string("expected ") + what + " (a non-negative integer), got " +
                                     quote(token));
        }
        last_token_ = start;
        return value;
    }

    std::size_t pos() const { return pos_; }
    void set_pos(std::size_t p) { pos_ = p; }
    std::size_t last_token() const { return last_token_; }

private:
    void comment(std::size_t offset, std::string_view text) {
        std::size_t i = 0;
        while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
        text.remove_prefix(i);
        if (text.substr(0, 4) != "MAX=") return;
        std::string_view value = text.substr(4);
        while (!value.empty() && is_space(static_cast<unsigned char>(value.back())))
            value.remove_suffix(1);
        if (h_.max) in_.fail_text(offset, "a second #MAX comment " + quote(text));
        double m = 0;
        auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), m);
        if (ec != std::errc() || end != value.data() + value.size() || !std::isfinite(m) ||
            !(m > 0)) {
            in_.fail_text(offset, "expected #MAX=<a finite positive number>, got " +
                                      quote(std::string("#") + std::string(text)));
        }
        h_.max = m;
        h_.max_text = std::string(value);
    }

    const Input& in_;
    Header& h_;
    std::size_t pos_ = 2;
    std::size_t last_token_ = 0;
};

Header parse_header(const Input& in) {
    Header h;
    const auto* d = in.data();
    if (in.size() < 2 || d[0] != 'P' || d[1] < '1' || d[1] > '6') {
        std::string_view head(reinterpret_cast<const char*>(d), std::min<std::size_t>(in.size(), 2));
        in.fail_text(0, "expected a netpbm magic number P1-P6, got " + quote(head));
    }
    h.kind = static_cast<char>(d[1]);
    HeaderParser p(in, h);
    if (in.size() > 2 && !is_space(d[2]) && d[2] != '#')
        in.fail_text(2, "expected whitespace after the magic number P" + std::string(1, h.kind));
    constexpr std::uint64_t int_max = 0x7fffffff;
    h.width = p.number("width", int_max);
    std::size_t size_at = p.last_token();
    h.height = p.number("height", int_max);
    in.check_size(h.width, h.height, size_at, true);
    const bool bitmap = h.kind == '1' || h.kind == '4';
    if (!bitmap) {
        const bool binary = h.kind == '5' || h.kind == '6';
        const std::uint64_t limit = binary ? 65535 : std::uint64_t(std::numeric_limits<std::int64_t>::max());
        h.maxval = p.number("colour resolution", limit);
        if (h.maxval == 0) in.fail_text(p.last_token(), "colour resolution must be at least 1, got 0");
    }
    // After the last header token exactly one whitespace byte precedes the raster (netpbm);
    // plain formats allow more whitespace, but no comment any more.
    std::size_t after = p.pos();
    if (bitmap) {
        // P1/P4: comments may still follow the height.
        if (h.kind == '1') {
            p.skip_space_and_comments();
            after = p.pos();
        } else {
            // one whitespace byte, comments allowed before it as in the header.
            p.set_pos(after);
            if (after < in.size() && d[after] == '#') {
                p.skip_space_and_comments();
                after = p.pos();
            } else if (after < in.size()) {
                ++after;
            }
        }
        h.raster = after;
        return h;
    }
    if (after < in.size() && d[after] == '#')
        in.fail_text(after, "a comment after the colour resolution, where the raster begins");
    if (after >= in.size()) in.fail_text(after, "expected the raster after the colour resolution, got end of file");
    h.raster = after + 1;
    return h;
}

// Samples [first, last) of a plain raster from clean text (decimal.hpp), each stored
// `copies` times: v = s * scale in double, as a float.
template <int copies>
bool parse_clean_samples(const unsigned char* begin, const unsigned char* end,
                         const unsigned char* readable_end, std::uint64_t first, std::uint64_t last,
                         std::uint64_t maxval, double scale, float* out) {
    float* dst = out + first * copies;
    const auto store = [&](std::uint64_t s) {
        const float v = static_cast<float>(static_cast<double>(s) * scale);
        for (int c = 0; c < copies; ++c) *dst++ = v;
    };
    return parse_clean_decimals(begin, end, readable_end, last - first, maxval, store);
}

// The same for P3 (channels_per_sample 1) or P2 (3: grey to RGB); false when the fast path
// gives up (a number of more than 19 digits, or above maxval).
bool parse_clean_samples(const unsigned char* begin, const unsigned char* end,
                         const unsigned char* readable_end, std::uint64_t first, std::uint64_t last,
                         std::uint64_t maxval, double scale, float* out, int channels_per_sample) {
    return channels_per_sample == 1
               ? parse_clean_samples<1>(begin, end, readable_end, first, last, maxval, scale, out)
               : parse_clean_samples<3>(begin, end, readable_end, first, last, maxval, scale, out);
}

// The plain (ASCII) raster: `count` unsigned integers <= maxval separated by whitespace,
// each converted by `scale` as it is read. The raster is cut into pieces at whitespace; a first
// parallel pass counts the samples of each piece, a second parses every piece into its place.
// Errors are reported for the earliest piece that has one, so they do not depend on threads.
// A piece of only digits and whitespace (all of them, in a good file) is counted and parsed by
// the fast code of decimal.hpp; any other piece, or one the fast code gives up on, by the exact
// byte-by-byte code below, which words the errors.
class PlainRaster {
public:
    PlainRaster(const Input& in, const Header& h) : in_(in), h_(h) {}

    // channels_per_sample: 1 for P3 (each sample is a channel), 3 for P2 (grey to RGB).
    void read(float* out, std::uint64_t count, double scale, int channels_per_sample) {
        const std::size_t end = in_.size();
        const Pieces p = cut();
        const std::uint64_t found = p.first.back();
        if (found < count) {
            in_.fail_text(end, "too few samples: expected " + std::to_string(count) + ", found " +
                                   std::to_string(found) + " (end of file at " +
                                   where(found, channels_per_sample) + ")");
        }
        std::vector<std::optional<std::pair<std::size_t, std::string>>> errors(p.count());
        parallel_for(p.count(), [&](int k) {
            if (p.first[k] >= count) return;
            errors[k] =
                parse(p, k, std::min(count, p.first[k + 1]), out, scale, channels_per_sample);
        });
        for (const auto& e : errors)
            if (e) in_.fail_text(e->first, e->second);
        if (found > count) {
            in_.fail_text(token_offset(p.bounds, p.first, count),
                          "too many samples: the image has " + std::to_string(count) +
                              " but more follow");
        }
    }

private:
    // The raster cut at whitespace, and where the samples of each piece go.
    struct Pieces {
        std::vector<std::size_t> bounds;   // piece k: bytes [bounds[k], bounds[k + 1])
        std::vector<std::uint64_t> first;  // the number of its first sample; last: one past
        std::vector<unsigned char> clean;  // holds only digits and whitespace
        int count() const { return static_cast<int>(clean.size()); }
    };

    // Cuts the raster into pieces and counts their samples.
    Pieces cut() const {
        Pieces p;
        p.bounds = split(h_.raster, in_.size(), 4096);
        const int n = static_cast<int>(p.bounds.size()) - 1;
        p.first.assign(n + 1, 0);
        p.clean.assign(n, 0);
        parallel_for(n, [&](int k) {
            const std::size_t from = p.bounds[k], to = p.bounds[k + 1];
            const DecimalScan scan = scan_decimals({in_.data() + from, to - from});
            p.clean[k] = scan.clean;
            p.first[k + 1] = scan.clean ? scan.numbers : count_tokens(from, to);
        });
        for (int k = 0; k < n; ++k) p.first[k + 1] += p.first[k];
        return p;
    }

    // Cuts [begin, end) at whitespace into pieces of about 1 MiB (at most max_pieces): the
    // boundaries, first begin, last end.
    std::vector<std::size_t> split(std::size_t begin, std::size_t end, std::size_t max_pieces) const {
        const std::size_t piece_bytes = std::size_t{1} << 20;
        const int pieces = static_cast<int>(std::min(max_pieces, (end - begin) / piece_bytes + 1));
        std::vector<std::size_t> bounds(pieces + 1, end);
        bounds[0] = begin;
        for (int k = 1; k < pieces; ++k) {
            std::size_t b = std::max(bounds[k - 1], begin + (end - begin) / pieces * k);
            while (b < end && !is_space(in_.data()[b])) ++b;
            bounds[k] = b;
        }
        return bounds;
    }

    std::uint64_t count_tokens(std::size_t from, std::size_t to) const {
        const unsigned char* d = in_.data();
        std::uint64_t n = 0;
        bool in_token = false;
        for (std::size_t i = from; i < to; ++i) {
            const bool space = is_space(d[i]);
            n += !space && !in_token;
            in_token = !space;
        }
        return n;
    }

    // The byte offset of sample number `index` (it exists).
    std::size_t token_offset(const std::vector<std::size_t>& bounds, const std::vector<std::uint64_t>& first,
                             std::uint64_t index) const {
        std::size_t k = 0;
        while (first[k + 1] <= index) ++k;
        const unsigned char* d = in_.data();
        std::uint64_t n = first[k];
        for (std::size_t i = bounds[k]; i < bounds[k + 1]; ++i) {
            if (!is_space(d[i]) && (i == bounds[k] || is_space(d[i - 1]))) {
                if (n == index) return i;
                ++n;
            }
        }
        return bounds[k + 1];
    }

    // Parses the samples of piece k up to `last` (not included); returns the first problem, if
    // any. The fast path first where it applies, else (or when it gives up) the exact one.
    std::optional<std::pair<std::size_t, std::string>> parse(const Pieces& p, int k,
                                                             std::uint64_t last, float* out,
                                                             double scale,
                                                             int channels_per_sample) const {
        const unsigned char* d = in_.data();
        if (p.clean[k] && parse_clean_samples(d + p.bounds[k], d + p.bounds[k + 1], d + in_.size(),
                                              p.first[k], last, h_.maxval, scale, out,
                                              channels_per_sample))
            return std::nullopt;
        return parse_exact(p.bounds[k], p.bounds[k + 1], p.first[k], last, out, scale,
                           channels_per_sample);
    }

    // Parses samples [index, last) from bytes [from, to) a byte at a time, checking everything.
    std::optional<std::pair<std::size_t, std::string>> parse_exact(
        std::size_t from, std::size_t to, std::uint64_t index, std::uint64_t last, float* out,
        double scale, int channels_per_sample) const {
        const unsigned char* d = in_.data();
        const std::uint64_t maxval = h_.maxval;
        std::size_t pos = from;
        float* dst = out + index * channels_per_sample;
        for (; index < last; ++index) {
            while (is_space(d[pos])) ++pos;  // a token follows: the counts say so
            const std::size_t start = pos;
            // Up to 19 digits cannot overflow 64 bits; longer numbers are checked digit by digit.
            std::uint64_t s = 0;
            bool overflow = false;
            const std::size_t fast_end = std::min(to, start + 19);
            while (pos < fast_end && static_cast<unsigned>(d[pos] - '0') < 10u) s = s * 10 + (d[pos++] - '0');
            while (pos < to && static_cast<unsigned>(d[pos] - '0') < 10u) {
                const unsigned digit = d[pos] - '0';
                overflow |= s > (std::numeric_limits<std::uint64_t>::max() - digit) / 10;
                s = s * 10 + digit;
                ++pos;
            }
            if (pos == start || (pos < to && !is_space(d[pos]))) {
                while (pos < to && !is_space(d[pos])) ++pos;
                const std::string_view token(reinterpret_cast<const char*>(d) + start, pos - start);
                if (token[0] == '#') {
                    return std::pair{start, std::string("a comment inside the raster (comments are "
                                                        "allowed only in the header)")};
                }
                return std::pair{start, "expected a sample (a non-negative integer) for " +
                                            where(index, channels_per_sample) + ", got " + quote(token)};
            }
            if (overflow || s > maxval) {
                const std::string_view token(reinterpret_cast<const char*>(d) + start, pos - start);
                return std::pair{start, "sample " + std::string(token) + " for " +
                                            where(index, channels_per_sample) +
                                            " is above the colour resolution " + std::to_string(maxval)};
            }
            const float v = static_cast<float>(static_cast<double>(s) * scale);
            for (int c = 0; c < channels_per_sample; ++c) *dst++ = v;
        }
        return std::nullopt;
    }

    std::string where(std::uint64_t i, int channels_per_sample) const {
        const int per_pixel = channels_per_sample == 3 ? 1 : 3;
        std::uint64_t pixel = i / per_pixel;
        std::string s = "pixel (" + std::to_string(pixel % h_.width) + ", " +
                        std::to_string(pixel / h_.width) + ")";
        if (per_pixel == 3) s += " channel " + std::string(1, "RGB"[i % 3]);
        return s;
    }

    const Input& in_;
    const Header& h_;
};

// The plain raster of a big file, in pieces of 1 MiB of the file, each read by a worker into a
// buffer of its own: the file is never held whole (fresh memory costs a page fault per 4 KiB;
// for P3 the file is about twice the image), and threads read and parse in parallel. A first
// pass counts the samples of every piece, a second reads each piece again (from the page
// cache: cheap) and parses it into place. Only for files the fast path of decimal.hpp takes
// whole; on anything else read() returns false, and the caller reads the file the general
// way, which says what is wrong.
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

void read_plain_bits(const Input& in, const Header& h, Image& img) {
    const auto* d = in.data();
    std::size_t pos = h.raster;
    float* out = img.values().data();
    const std::uint64_t count = h.width * h.height;
    for (std::uint64_t i = 0; i < count; ++i) {
        while (pos < in.size() && is_space(d[pos])) ++pos;
        if (pos >= in.size()) {
            in.fail_text(pos, "too few bits: expected " + std::to_string(count) + ", found " +
                                  std::to_string(i));
        }
        if (d[pos] != '0' && d[pos] != '1') {
            in.fail_text(pos, "expected a bit 0 or 1, got " +
                                  quote(std::string_view(reinterpret_cast<const char*>(d) + pos, 1)));
        }
        const float v = d[pos] == '1' ? 0.0f : 1.0f;  // 1 is black
        out[0] = out[1] = out[2] = v;
        out += 3;
        ++pos;
    }
}

std::uint64_t binary_row_bytes(const Header& h) {
    const int samples_per_pixel = h.kind == '6' ? 3 : 1;
    const std::uint64_t bytes_per_sample = h.maxval > 255 ? 2 : 1;
    return h.kind == '4' ? (h.width + 7) / 8 : h.width * samples_per_pixel * bytes_per_sample;
}

// Called before the image is allocated, so a small file claiming a huge raster costs nothing.
void check_binary_raster(const Input& in, const Header& h) {
    const std::uint64_t needed = binary_row_bytes(h) * h.height;
    const std::uint64_t have = in.size() - std::min<std::size_t>(h.raster, in.size());
    if (have < needed) {
        in.fail_binary(in.size(), "truncated raster: expected " + std::to_string(needed) +
                                      " bytes, found " + std::to_string(have));
    }
}

void read_binary(const Input& in, const Header& h, Image& img, double scale) {
    const bool bitmap = h.kind == '4';
    const int samples_per_pixel = h.kind == '6' ? 3 : 1;
    const std::uint64_t bytes_per_sample = h.maxval > 255 ? 2 : 1;
    const std::uint64_t row_bytes = binary_row_bytes(h);
    const unsigned char* base = in.data() + h.raster;
    const int w = img.width();
    parallel_for_rows(img.height(), w, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const unsigned char* src = base + row_bytes * y;
            float* out = img.row(y).data();
            for (int x = 0; x < w; ++x) {
                if (bitmap) {
                    float v = (src[x >> 3] >> (7 - (x & 7)) & 1) ? 0.0f : 1.0f;
                    out[3 * x] = out[3 * x + 1] = out[3 * x + 2] = v;
                    continue;
                }
                for (int k = 0; k < samples_per_pixel; ++k) {
                    std::uint64_t i = static_cast<std::uint64_t>(x) * samples_per_pixel + k;
                    unsigned s = bytes_per_sample == 2 ? (src[2 * i] << 8 | src[2 * i + 1]) : src[i];
                    if (s > h.maxval) {
                        in.fail_binary(h.raster + row_bytes * y + i * bytes_per_sample,
                                       "sample " + std::to_string(s) + " for pixel (" +
                                           std::to_string(x) + ", " + std::to_string(y) +
                                           ") is above the colour resolution " +
                                           std::to_string(h.maxval));
                    }
                    float v = static_cast<float>(s * scale);
                    if (samples_per_pixel == 3) {
                        out[3 * x + k] = v;
                    } else {
                        out[3 * x] = out[3 * x + 1] = out[3 * x + 2] = v;
                    }
                }
            }
        }
    });
}

std::string_view variant_name(char kind) {
    switch (kind) {
        case '1': return "P1 (plain bitmap)";
        case '2': return "P2 (plain greyscale)";
        case '3': return "P3 (plain RGB)";
        case '4': return "P4 (binary bitmap)";
        case '5': return "P5 (binary greyscale)";
        default: return "P6 (binary RGB)";
    }
}

void describe(const Header& h, LoadedImage& result) {
    result.info.format = "ppm";
    // Without #MAX, an ordinary netpbm file holds display code values (LDR).
    result.info.ldr = !h.max && h.maxval <= 65535;
    auto& f = result.info.fields;
    f.emplace_back("variant", variant_name(h.kind));
    f.emplace_back("width", std::to_string(h.width));
    f.emplace_back("height", std::to_string(h.height));
    if (h.kind != '1' && h.kind != '4') f.emplace_back("colour resolution", std::to_string(h.maxval));
    f.emplace_back("MAX", h.max ? h.max_text : std::string("absent (1)"));
}

}  // namespace

bool sniff_netpbm(std::span<const unsigned char> head) {
    return head.size() >= 2 && head[0] == 'P' && head[1] >= '1' && head[1] <= '6' &&
           (head.size() == 2 || is_space(head[2]) || head[2] == '#');
}

LoadedImage read_netpbm(std::span<const unsigned char> bytes, const std::string& path,
                        const ReadOptions& options) {
    Input in(bytes, path, options);
    Header h = parse_header(in);

    // Check that the file can hold the claimed raster before allocating it.
    const std::uint64_t pixels = h.width * h.height;
    const std::uint64_t have = in.size() - std::min(h.raster, in.size());
    const bool plain = h.kind <= '3';
    if (plain) {
        const std::uint64_t samples = pixels * (h.kind == '3' ? 3 : 1);
        // A plain sample takes a digit, and all but the last a separator (P1: one digit).
        const std::uint64_t min_bytes = h.kind == '1' ? samples : 2 * samples - 1;
        const bool too_short = h.kind == '1' ? samples > have : samples > (have + 1) / 2;
        if (too_short) {
            in.fail_text(in.size(), "too few samples: " + std::to_string(h.width) + "x" +
                                        std::to_string(h.height) + " needs " + std::to_string(samples) +
                                        " samples, at least " + std::to_string(min_bytes) +
                                        " bytes, but only " + std::to_string(have) + " remain");
        }
    }

    if (!plain) check_binary_raster(in, h);

    LoadedImage result;
    result.image = Image(static_cast<int>(h.width), static_cast<int>(h.height), Image::Uninitialized{});
    const double m = h.max.value_or(1.0);
    const double scale = m / static_cast<double>(h.maxval);
    switch (h.kind) {
        case '1': read_plain_bits(in, h, result.image); break;
        case '2':
        case '3':
            PlainRaster(in, h)
                .read(result.image.values().data(), pixels * (h.kind == '3' ? 3 : 1), scale,
                      h.kind == '3' ? 1 : 3);
            break;
        default: read_binary(in, h, result.image, scale); break;
    }

    describe(h, result);
    return result;
}

std::optional<LoadedImage> read_netpbm_file(const std::filesystem::path& path, const ReadOptions& options) {
    // Plain rasters of big files only (smaller ones are read whole); the header must be within
    // the first 64 KiB.
    constexpr std::size_t big_file = std::size_t{8} << 20;
    constexpr std::size_t head_bytes = std::size_t{64} << 10;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
    const std::uint64_t file_size = std::filesystem::file_size(path, ec);
    if (ec || file_size <= big_file) return std::nullopt;
    std::vector<unsigned char> head(head_bytes);
    {
        std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
        if (!file) return std::nullopt;
        head.resize(std::fread(head.data(), 1, head.size(), file.get()));
    }
    Header h;
    try {
        if (!sniff_netpbm(std::span<const unsigned char>(head.data(), std::min<std::size_t>(head.size(), 64))))
            return std::nullopt;
        h = parse_header(Input(head, path.string(), options));
    } catch (const Error&) {
        return std::nullopt;
    }
    if ((h.kind != '2' && h.kind != '3') || h.raster >= head.size()) return std::nullopt;
    const int channels_per_sample = h.kind == '3' ? 1 : 3;
    const std::uint64_t samples = h.width * h.height * (h.kind == '3' ? 3 : 1);
    if (samples > (file_size - h.raster + 1) / 2) return std::nullopt;
    LoadedImage result;
    result.image = Image(static_cast<int>(h.width), static_cast<int>(h.height), Image::Uninitialized{});
    const double scale = h.max.value_or(1.0) / static_cast<double>(h.maxval);
    if (!PlainFile(path, h, file_size).read(result.image.values().data(), samples, scale, channels_per_sample))
        return std::nullopt;
    describe(h, result);
    return result;
}

}  // namespace hdrtone::io
