// SPDX-License-Identifier: MIT
// OpenEXR's RLE, ZIPS and ZIP block codecs. Both first split the block's bytes into two halves
// (the even-indexed bytes, then the odd-indexed ones: the low and high bytes of HALF samples
// end up apart) and replace each byte by its difference to the previous one plus 128, which
// turns smooth images into long runs of similar bytes. RLE then codes runs (a signed count
// byte: n >= 0 repeats the next byte n + 1 times, n < 0 copies -n literal bytes); ZIP/ZIPS
// deflate the result into one zlib stream.

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "io/deflate.hpp"
#include "io/exr_codec.hpp"

namespace hdrtone::io::exr {

namespace {

// A per-thread buffer reused by every block the thread decodes: a fresh allocation per block
// (blocks of 100s of KiB are mmapped) costs a page fault per page and a zero fill.
std::span<unsigned char> scratch(std::size_t size) {
    thread_local std::vector<unsigned char> buffer;
    if (buffer.size() < size) buffer.resize(size);
    return {buffer.data(), size};
}

// Undoes the predictor and interleaves the two halves into `out` in one pass. The predictor runs
// over all of `t`, the low half first; the value where the high half starts is the sum of the
// low half's deltas (a reduction the compiler vectorises), so both halves are then undone as two
// independent chains, each output pair written at once.
void unpredict_and_interleave(std::span<const unsigned char> t, std::span<unsigned char> out) {
    const std::size_t n = t.size();
    if (n == 0) return;
    const unsigned char* p = t.data();
    const std::size_t half = (n + 1) / 2, pairs = n / 2;
    unsigned char* o = out.data();
    unsigned char lo = p[0];
    if (pairs == 0) {
        o[0] = lo;
        return;
    }
    std::uint64_t sum = 0;  // deltas of the low half after its first byte, then the high half's first
    for (std::size_t i = 1; i <= half; ++i) sum += p[i];
    unsigned char hi = static_cast<unsigned char>(p[0] + sum - 128 * static_cast<std::uint64_t>(half));
    const unsigned char* h = p + half;
    o[0] = lo;
    o[1] = hi;
    for (std::size_t i = 1; i < pairs; ++i) {
        lo = static_cast<unsigned char>(lo + p[i] - 128);
        hi = static_cast<unsigned char>(hi + h[i] - 128);
        o[2 * i] = lo;
        o[2 * i + 1] = hi;
    }
    if (n & 1) o[n - 1] = static_cast<unsigned char>(lo + p[pairs] - 128);
}

// Splits `raw` into even and odd bytes and applies the predictor.
std::vector<unsigned char> deinterleave_and_predict(std::span<const unsigned char> raw) {
    const std::size_t n = raw.size();
    std::vector<unsigned char> t(n);
    const std::size_t half = (n + 1) / 2;
    for (std::size_t i = 0; i < half; ++i) t[i] = raw[2 * i];
    for (std::size_t i = 0; i < n / 2; ++i) t[half + i] = raw[2 * i + 1];
    unsigned char prev = n ? t[0] : 0;
    for (std::size_t i = 1; i < n; ++i) {
        const unsigned char cur = t[i];
        t[i] = static_cast<unsigned char>(cur - prev + 128);
        prev = cur;
    }
    return t;
}

}  // namespace

void decompress_rle(std::span<const unsigned char> in, std::span<unsigned char> out) {
    const std::span<unsigned char> t = scratch(out.size());
    std::size_t i = 0, o = 0;
    while (i < in.size()) {
        const auto count = static_cast<signed char>(in[i++]);
        if (count < 0) {
            const std::size_t n = static_cast<std::size_t>(-count);
            if (in.size() - i < n)
                throw CodecError("RLE literal run of " + std::to_string(n) + " bytes at byte " + std::to_string(i - 1) +
                                 " of the block runs past its end");
            if (t.size() - o < n)
                throw CodecError("RLE data decodes to more than the block's " + std::to_string(out.size()) + " bytes");
            std::memcpy(t.data() + o, in.data() + i, n);
            i += n;
            o += n;
        } else {
            const std::size_t n = static_cast<std::size_t>(count) + 1;
            if (i >= in.size())
                throw CodecError("RLE run at byte " + std::to_string(i - 1) + " of the block has no value byte");
            if (t.size() - o < n)
                throw CodecError("RLE data decodes to more than the block's " + std::to_string(out.size()) + " bytes");
            std::memset(t.data() + o, in[i++], n);
            o += n;
        }
    }
    if (o != t.size())
        throw CodecError("RLE data decodes to " + std::to_string(o) + " bytes, expected " + std::to_string(t.size()));
    unpredict_and_interleave(t, out);
}

std::vector<unsigned char> compress_rle(std::span<const unsigned char> raw) {
    const std::vector<unsigned char> t = deinterleave_and_predict(raw);
    std::vector<unsigned char> out;
    out.reserve(t.size() + t.size() / 64 + 2);
    const std::size_t n = t.size();
    std::size_t literal_start = 0, i = 0;
    auto flush_literals = [&](std::size_t end) {
        while (literal_start < end) {
            const std::size_t k = std::min<std::size_t>(127, end - literal_start);
            out.push_back(static_cast<unsigned char>(-static_cast<int>(k)));
            out.insert(out.end(), t.begin() + literal_start, t.begin() + literal_start + k);
            literal_start += k;
        }
    };
    while (i < n) {
        std::size_t run = 1;
        while (i + run < n && run < 128 && t[i + run] == t[i]) ++run;
        if (run >= 3) {
            flush_literals(i);
            out.push_back(static_cast<unsigned char>(run - 1));
            out.push_back(t[i]);
            i += run;
            literal_start = i;
        } else {
            i += run;
        }
    }
    flush_literals(n);
    return out;
}

void decompress_zip(std::span<const unsigned char> in, std::span<unsigned char> out) {
    const std::span<unsigned char> t = scratch(out.size());
    try {
        zlib_decompress_into(in, t);
    } catch (const ZlibError& e) {
        throw CodecError(std::string("zlib data at byte ") + std::to_string(e.offset()) + " of the block: " + e.what());
    }
    unpredict_and_interleave(t, out);
}

std::vector<unsigned char> compress_zip(std::span<const unsigned char> raw) {
    // Level 4: OpenEXR's default ZIP level (3.x) and about its size at a fraction of level 9's time.
    return zlib_compress(deinterleave_and_predict(raw), 4);
}

}  // namespace hdrtone::io::exr
