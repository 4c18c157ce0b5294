// SPDX-License-Identifier: MIT
// Plain (text) netpbm rasters held in memory: P2, P3 and P1.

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
template <int copies>
bool parse_clean_copies(const unsigned char* begin, const unsigned char* end,
                         const unsigned char* readable_end, std::uint64_t first, std::uint64_t last,
                         std::uint64_t maxval, double scale, float* out) {
    float* dst = out + first * copies;
    const auto store = [&](std::uint64_t s) {
        const float v = static_cast<float>(static_cast<double>(s) * scale);
        for (int c = 0; c < copies; ++c) *dst++ = v;
    };
    return parse_clean_decimals(begin, end, readable_end, last - first, maxval, store);
}

}  // namespace

// The same for P3 (channels_per_sample 1) or P2 (3: grey to RGB); false when the fast path
// gives up (a number of more than 19 digits, or above maxval).
bool parse_clean_samples(const unsigned char* begin, const unsigned char* end,
                         const unsigned char* readable_end, std::uint64_t first, std::uint64_t last,
                         std::uint64_t maxval, double scale, float* out, int channels_per_sample) {
    return channels_per_sample == 1
               ? parse_clean_copies<1>(begin, end, readable_end, first, last, maxval, scale, out)
               : parse_clean_copies<3>(begin, end, readable_end, first, last, maxval, scale, out);
}

// Parses samples [index, last) from bytes [from, to) a byte at a time, checking everything;
// returns the first problem (offset in d, message), if any.
std::optional<std::pair<std::size_t, std::string>> parse_plain_exact(const unsigned char* d, std::size_t from,
                                                                     std::size_t to, std::uint64_t index,
                                                                     std::uint64_t last, const Header& h, float* out,
                                                                     double scale, int channels_per_sample) {
    const std::uint64_t maxval = h.maxval;
    std::size_t pos = from;
    float* dst = out;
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
                                        sample_place(h, index, channels_per_sample) + ", got " + quote(token)};
        }
        if (overflow || s > maxval) {
            const std::string_view token(reinterpret_cast<const char*>(d) + start, pos - start);
            return std::pair{start, "sample " + std::string(token) + " for " +
                                        sample_place(h, index, channels_per_sample) +
                                        " is above the colour resolution " + std::to_string(maxval)};
        }
        const float v = static_cast<float>(static_cast<double>(s) * scale);
        for (int c = 0; c < channels_per_sample; ++c) *dst++ = v;
    }
    return std::nullopt;
}

std::string sample_place(const Header& h, std::uint64_t i, int channels_per_sample) {
    const int per_pixel = channels_per_sample == 3 ? 1 : 3;
    std::uint64_t pixel = i / per_pixel;
    std::string s = "pixel (" + std::to_string(pixel % h.width) + ", " + std::to_string(pixel / h.width) + ")";
    if (per_pixel == 3) s += " channel " + std::string(1, "RGB"[i % 3]);
    return s;
}

// The plain (ASCII) raster: `count` unsigned integers <= maxval separated by whitespace,
// each converted by `scale` as it is read. The raster is cut into pieces at whitespace; a first
// parallel pass counts the samples of each piece, a second parses every piece into its place.
// Errors are reported for the earliest piece that has one, so they do not depend on threads.
// A piece of only digits and whitespace (all of them, in a good file) is counted and parsed by
// the fast code of decimal.hpp; any other piece, or one the fast code gives up on, by the exact
// byte-by-byte code below, which words the errors.
namespace {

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

    std::optional<std::pair<std::size_t, std::string>> parse_exact(
        std::size_t from, std::size_t to, std::uint64_t index, std::uint64_t last, float* out,
        double scale, int channels_per_sample) const {
        return parse_plain_exact(in_.data(), from, to, index, last, h_, out + index * channels_per_sample, scale,
                                 channels_per_sample);
    }
    std::string where(std::uint64_t i, int channels_per_sample) const {
        return sample_place(h_, i, channels_per_sample);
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
}  // namespace

void read_plain_raster(const Input& in, const Header& h, float* out, std::uint64_t count, double scale,
                       int channels_per_sample) {
    PlainRaster(in, h).read(out, count, scale, channels_per_sample);
}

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

}  // namespace hdrtone::io::netpbm
