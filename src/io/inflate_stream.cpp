// SPDX-License-Identifier: MIT
// ZlibReader: INFLATE (RFC 1951) in a zlib stream (RFC 1950), pulled from a source a block at a
// time and handed out a piece at a time. Codes of up to 9 bits (most symbols) are decoded by one
// table look-up, longer ones a bit at a time by length (the method of RFC 1951 section 3.2.2,
// as zlib's puff.c does): simpler than inflate.cpp's two-level tables and its fast loop. Every check of inflate.cpp is made in the same order,
// with the same message and offset, so that a streamed PNG fails as the whole-image read does.

#include "io/inflate_stream.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

#include "io/checksum.hpp"
#include "io/deflate_tables.hpp"
#include "io/huffman_build.hpp"

namespace hdrtone::io {

namespace {

using namespace deflate;

constexpr std::size_t input_block = std::size_t{1} << 16;

std::string hex(std::uint32_t v) {
    static const char digits[] = "0123456789abcdef";
    std::string s = "0x";
    for (int k = 7; k >= 0; --k) s += digits[(v >> (4 * k)) & 15];
    return s;
}

}  // namespace

ZlibReader::ZlibReader(Source source, std::uint64_t stream_size, std::uint64_t expected_size)
    : source_(std::move(source)), stream_size_(stream_size), expected_(expected_size), input_(input_block) {
    window_.reserve(4 * window_size);
}

void ZlibReader::fail(std::uint64_t offset, const std::string& message) const {
    // Past the end the reader supplies zero bits: the real problem is the missing data.
    if (overrun())
        throw ZlibError(static_cast<std::size_t>(stream_size_), "zlib stream is truncated inside a compressed block");
    throw ZlibError(static_cast<std::size_t>(std::min(offset, stream_size_)), message);
}

void ZlibReader::check_truncated() const {
    if (overrun()) fail(stream_size_, "zlib stream is truncated inside a compressed block");
}

unsigned char ZlibReader::next_byte() {
    if (input_pos_ == input_end_) {
        input_pos_ = 0;
        input_end_ = source_(input_);
        if (input_end_ == 0) {  // past the end: zeros
            ++loaded_;
            return 0;
        }
    }
    ++loaded_;
    return input_[input_pos_++];
}

void ZlibReader::refill() {
    while (count_ <= 56) {
        buffer_ |= std::uint64_t{next_byte()} << count_;
        count_ += 8;
    }
}

std::uint32_t ZlibReader::bits(int n) {
    if (count_ < n) refill();
    const auto v = static_cast<std::uint32_t>(buffer_ & ((std::uint64_t{1} << n) - 1));
    buffer_ >>= n;
    count_ -= n;
    return v;
}

std::uint64_t ZlibReader::align_to_byte() {
    const int drop = count_ % 8;
    buffer_ >>= drop;
    count_ -= drop;
    return byte_position();
}

void ZlibReader::check_header() {
    // RFC 1950 section 2.2: CMF (method and window), FLG (check bits, FDICT, level).
    if (stream_size_ < 2)
        throw ZlibError(static_cast<std::size_t>(stream_size_), "zlib stream is truncated: the 2-byte header is missing");
    const unsigned cmf = bits(8), flg = bits(8);
    if ((cmf & 15) != 8)
        throw ZlibError(0, "zlib compression method is " + std::to_string(cmf & 15) + ", expected 8 (deflate)");
    if ((cmf >> 4) > 7)
        throw ZlibError(0, "zlib window size 2^" + std::to_string((cmf >> 4) + 8) + " is larger than 32 KiB");
    if ((cmf * 256 + flg) % 31 != 0) throw ZlibError(1, "zlib header check bits (FCHECK) are wrong");
    if (flg & 0x20) throw ZlibError(1, "zlib preset dictionary (FDICT) is not allowed");
    state_ = State::between_blocks;
}

std::string ZlibReader::build(Code& code, std::span<const std::uint8_t> lengths, bool allow_sparse) {
    code.count.fill(0);
    for (std::uint8_t l : lengths) ++code.count[l];
    code.count[0] = 0;
    int used = 0;
    std::int32_t left = 1;  // codes still free at the current length
    for (int len = 1; len <= max_bits; ++len) {
        left = 2 * left - code.count[len];
        used += code.count[len];
        if (left < 0) return "over-subscribed (more codes than the lengths allow)";
    }
    if (left > 0 && !(allow_sparse && used <= 1 && code.count[1] == used))
        return "incomplete (the lengths leave codes unused)";
    std::array<std::uint16_t, 16> offset{};
    for (int len = 1; len < max_bits; ++len) offset[len + 1] = static_cast<std::uint16_t>(offset[len] + code.count[len]);
    for (std::size_t s = 0; s < lengths.size(); ++s)
        if (lengths[s] != 0) code.symbol[offset[lengths[s]]++] = static_cast<std::uint16_t>(s);
    std::array<std::uint16_t, literal_length_symbols> codes{};
    canonical_codes(lengths, std::span(codes).first(lengths.size()));
    code.fast.fill(0);
    for (std::size_t s = 0; s < lengths.size(); ++s) {
        const unsigned len = lengths[s];
        if (len == 0 || len > fast_bits) continue;
        const auto entry = static_cast<std::uint16_t>(s << 4 | len);
        for (unsigned i = codes[s]; i < code.fast.size(); i += 1u << len) code.fast[i] = entry;
    }
    return "";
}

int ZlibReader::decode(const Code& code) {
    refill();
    if (const std::uint16_t e = code.fast[buffer_ & ((1u << fast_bits) - 1)]; e != 0) {
        buffer_ >>= e & 15;
        count_ -= e & 15;
        return e >> 4;
    }
    std::uint64_t b = buffer_;
    int value = 0, first = 0, index = 0;
    for (int len = 1; len <= max_bits; ++len) {
        value |= static_cast<int>(b & 1);
        b >>= 1;
        const int n = code.count[len];
        if (value - n < first) {
            buffer_ >>= len;
            count_ -= len;
            return code.symbol[index + (value - first)];
        }
        index += n;
        first = (first + n) << 1;
        value <<= 1;
    }
    return -1;
}

void ZlibReader::start_block() {
    refill();
    block_start_ = byte_position();
    last_ = bits(1) != 0;
    const std::uint32_t type = bits(2);
    if (type == 0) {
        const std::uint64_t pos = align_to_byte();
        if (pos + 4 > stream_size_) fail(stream_size_, "zlib stream is truncated in a stored block's length");
        const std::uint32_t len = bits(16), nlen = bits(16);
        if ((len ^ 0xffff) != nlen)
            fail(pos, "stored block length " + std::to_string(len) + " does not match its complement " +
                          std::to_string(nlen));
        if (len > stream_size_ - pos - 4)
            fail(stream_size_, "zlib stream is truncated: stored block of " + std::to_string(len) +
                                   " bytes has only " + std::to_string(stream_size_ - pos - 4));
        if (len > expected_ - written_) overflow(pos);
        stored_left_ = len;
        state_ = State::stored;
    } else if (type == 1) {
        static const std::array<Code, 2> fixed = [] {
            std::array<Code, 2> c;
            std::array<std::uint8_t, literal_length_symbols> lit{};
            for (int s = 0; s < literal_length_symbols; ++s) lit[s] = static_cast<std::uint8_t>(fixed_literal_length(s));
            std::array<std::uint8_t, 32> dist{};
            dist.fill(fixed_distance_length);
            build(c[0], lit, false);
            build(c[1], dist, false);
            return c;
        }();
        literal_code_ = &fixed[0];
        distance_code_ = &fixed[1];
        state_ = State::codes;
    } else if (type == 2) {
        dynamic_codes();
        literal_code_ = &literal_;
        distance_code_ = &distance_;
        state_ = State::codes;
    } else {
        fail(block_start_, "block type 3 is reserved (expected 0 stored, 1 fixed or 2 dynamic)");
    }
}

// Section 3.2.7: HLIT, HDIST, HCLEN, the code length code, then the run-length coded lengths.
void ZlibReader::dynamic_codes() {
    refill();
    const int hlit = static_cast<int>(bits(5)) + 257;
    const int hdist = static_cast<int>(bits(5)) + 1;
    const int hclen = static_cast<int>(bits(4)) + 4;
    if (hlit > 286)
        fail(block_start_, "dynamic block has " + std::to_string(hlit) + " literal/length codes, at most 286");
    if (hdist > distance_symbols)
        fail(block_start_, "dynamic block has " + std::to_string(hdist) + " distance codes, at most 30");
    std::array<std::uint8_t, code_length_symbols> cl_lengths{};
    refill();
    for (int i = 0; i < hclen; ++i) cl_lengths[code_length_order[i]] = static_cast<std::uint8_t>(bits(3));
    check_truncated();
    Code cl;
    if (std::string e = build(cl, cl_lengths, false); !e.empty()) fail(block_start_, "code length code is " + e);

    std::array<std::uint8_t, 286 + 30> lengths{};
    const int total = hlit + hdist;
    read_code_lengths(
        lengths, total,
        [&] {
            refill();
            const std::uint64_t at = byte_position();
            return std::pair{decode(cl), at};
        },
        [&](int n) { return bits(n); }, [&](std::uint64_t at, const std::string& m) { fail(at, m); });
    check_truncated();
    if (lengths[end_of_block] == 0) fail(block_start_, "dynamic block has no end-of-block code");
    if (std::string e = build(literal_, std::span(lengths).first(hlit), true); !e.empty())
        fail(block_start_, "literal/length code is " + e);
    if (std::string e = build(distance_, std::span(lengths).subspan(hlit, hdist), true); !e.empty())
        fail(block_start_, "distance code is " + e);
}

void ZlibReader::overflow(std::uint64_t pos) const {
    fail(pos, "data inflates to more than the expected " + std::to_string(expected_) + " bytes");
}

void ZlibReader::put(unsigned char byte) {
    window_.push_back(byte);
    ++written_;
}

// Section 3.2.5: a literal, a <length, backward distance> pair, or the end of the block.
void ZlibReader::symbol() {
    refill();
    const std::uint64_t at = byte_position();
    const int sym = decode(*literal_code_);
    if (sym >= 0 && sym < 256) {
        check_truncated();
        if (written_ == expected_) overflow(at);
        put(static_cast<unsigned char>(sym));
        return;
    }
    if (sym == end_of_block) {
        check_truncated();
        state_ = State::between_blocks;
        return;
    }
    if (sym < 0) fail(at, "invalid literal/length code");
    if (sym > 285) fail(at, "invalid length symbol " + std::to_string(sym));
    const std::size_t len = length_base[sym - 257] + bits(length_extra[sym - 257]);
    const int d = decode(*distance_code_);
    if (d < 0) fail(at, "invalid distance code");
    if (d >= distance_symbols) fail(at, "invalid distance symbol " + std::to_string(d));
    const std::size_t dist = distance_base[d] + bits(distance_extra[d]);
    check_truncated();
    if (dist > written_)
        fail(at, "distance " + std::to_string(dist) + " reaches back before the start of the data (" +
                     std::to_string(written_) + " bytes written)");
    if (len > expected_ - written_) overflow(at);
    for (std::size_t k = 0; k < len; ++k) {
        const unsigned char b = window_[window_.size() - dist];
        put(b);
    }
}

void ZlibReader::stored_bytes() {
    // Whole bytes still in the bit buffer first, then straight from the input.
    while (stored_left_ > 0 && count_ >= 8) {
        put(static_cast<unsigned char>(bits(8)));
        --stored_left_;
    }
    while (stored_left_ > 0) {
        if (input_pos_ == input_end_) {
            put(next_byte());  // loads the next block (the lengths were checked: no padding)
            --stored_left_;
            continue;
        }
        const std::size_t n = std::min<std::size_t>(stored_left_, input_end_ - input_pos_);
        window_.insert(window_.end(), input_.begin() + static_cast<std::ptrdiff_t>(input_pos_),
                       input_.begin() + static_cast<std::ptrdiff_t>(input_pos_ + n));
        input_pos_ += n;
        loaded_ += n;
        written_ += n;
        stored_left_ -= static_cast<std::uint32_t>(n);
    }
    state_ = State::between_blocks;
}

void ZlibReader::end_of_stream() {
    const std::uint64_t pos = align_to_byte();
    if (pos + 4 > stream_size_) fail(stream_size_, "zlib stream is truncated: the Adler-32 checksum is missing");
    std::uint32_t stored = 0;
    for (int k = 0; k < 4; ++k) stored = stored << 8 | bits(8);
    if (written_ != expected_)
        fail(pos, "data inflates to " + std::to_string(written_) + " bytes, expected " + std::to_string(expected_));
    adler_ = adler32(std::span(window_).subspan(summed_), adler_);
    summed_ = window_.size();
    if (stored != adler_) fail(pos, "Adler-32 checksum is " + hex(stored) + ", the data's is " + hex(adler_));
    state_ = State::done;
}

void ZlibReader::produce(std::size_t need) {
    if (taken_ > 2 * window_size) {
        // Keep the window the matches may reach into; the bytes dropped go into the Adler-32.
        adler_ = adler32(std::span(window_).subspan(summed_), adler_);
        const std::size_t drop = taken_ - window_size;
        window_.erase(window_.begin(), window_.begin() + static_cast<std::ptrdiff_t>(drop));
        taken_ -= drop;
        summed_ = window_.size();
    }
    while (window_.size() - taken_ < need && state_ != State::done) {
        switch (state_) {
            case State::header: check_header(); break;
            case State::between_blocks:
                if (last_) {
                    end_of_stream();
                } else {
                    start_block();
                }
                break;
            case State::stored: stored_bytes(); break;
            case State::codes: symbol(); break;
            case State::done: break;
        }
    }
}

void ZlibReader::read(std::span<unsigned char> out) {
    produce(out.size());
    if (window_.size() - taken_ < out.size())  // the stream ended well, but short of `out`
        throw ZlibError(static_cast<std::size_t>(stream_size_), "data inflates to " + std::to_string(written_) +
                                                                    " bytes, fewer than asked for");
    std::memcpy(out.data(), window_.data() + taken_, out.size());
    taken_ += out.size();
}

void ZlibReader::finish() {
    while (state_ != State::done) {
        taken_ = window_.size();
        produce(1);
    }
}

}  // namespace hdrtone::io
