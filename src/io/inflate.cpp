// SPDX-License-Identifier: MIT
// INFLATE (RFC 1951) inside a zlib stream (RFC 1950). Every field is checked: the zlib header,
// block types, stored lengths, code length sets (over-subscribed or incomplete), symbols,
// distances, the output size and the Adler-32. The output buffer has exactly the expected size
// and nothing is ever written past it.

#include <algorithm>
#include <array>
#include <cstdint>
#include <bit>
#include <cstring>
#include <string>

#include "io/checksum.hpp"
#include "io/deflate.hpp"
#include "io/deflate_tables.hpp"
#include "io/huffman_build.hpp"

namespace hdrtone::io {

namespace {

using namespace deflate;

// Bits are packed starting with the least significant bit of each byte (RFC 1951 section
// 3.1.1). The buffer holds at least 56 bits after refill(); past the end of the input it is
// padded with zeros, and overrun() tells when any padding was actually consumed.
class BitReader {
  public:
    BitReader(std::span<const unsigned char> in, std::size_t start)
        : data_(in.data()), size_(in.size()), next_(start) {}

    void refill() {
        if (next_ + 8 <= size_) {
            std::uint64_t word = 0;
            if constexpr (std::endian::native == std::endian::little) {
                std::memcpy(&word, data_ + next_, 8);  // one load instead of eight
            } else {
                for (int k = 7; k >= 0; --k) word = word << 8 | data_[next_ + k];
            }
            // Bits above count_ already hold the same upcoming bytes, so OR-ing them again is
            // harmless; only whole bytes are counted as loaded.
            buffer_ |= word << count_;
            const int bytes = (63 - count_) >> 3;
            next_ += bytes;
            count_ += 8 * bytes;
            return;
        }
        while (count_ <= 56) {
            const std::uint64_t byte = next_ < size_ ? data_[next_] : 0;
            buffer_ |= byte << count_;
            ++next_;
            count_ += 8;
        }
    }
    std::uint32_t peek(int n) const {
        return static_cast<std::uint32_t>(buffer_ & ((std::uint64_t{1} << n) - 1));
    }
    void consume(int n) {
        buffer_ >>= n;
        count_ -= n;
    }
    // Reads n <= 32 bits; call refill() first when more than the buffered bits may be needed.
    std::uint32_t bits(int n) {
        if (count_ < n) refill();
        const std::uint32_t v = peek(n);
        consume(n);
        return v;
    }
    std::uint64_t bit_position() const {
        return std::uint64_t{next_} * 8 - static_cast<std::uint64_t>(count_);
    }
    std::size_t byte_position() const { return static_cast<std::size_t>(bit_position() / 8); }
    bool overrun() const { return bit_position() > std::uint64_t{size_} * 8; }

    // Drops the bits up to the next byte boundary and reads bytes directly from there.
    std::size_t align_to_byte() {
        const std::size_t pos = static_cast<std::size_t>((bit_position() + 7) / 8);
        buffer_ = 0;
        count_ = 0;
        next_ = pos;
        return pos;
    }
    void skip_bytes_to(std::size_t pos) { next_ = pos; }
    const unsigned char* data() const { return data_; }
    std::size_t size() const { return size_; }

  private:
    const unsigned char* data_;
    std::size_t size_;
    std::size_t next_;
    std::uint64_t buffer_ = 0;
    int count_ = 0;
};

// A canonical Huffman code (RFC 1951 section 3.2.2) decoded by a table of the first
// `fast_bits` bits, with a walk over the code lengths for the rare longer codes.
class Huffman {
  public:
    static constexpr int fast_bits = 10;

    // Builds the code of `lengths`; returns an error text, or "" when the lengths are usable.
    // `allow_sparse`: an empty code, or one code of length one, is accepted (RFC 1951 allows
    // one distance code of one bit; zlib accepts the same for literal/length codes).
    std::string build(std::span<const std::uint8_t> lengths, bool allow_sparse) {
        count_.fill(0);
        fast_.fill(0);
        for (std::uint8_t l : lengths) ++count_[l];
        count_[0] = 0;
        int used = 0;
        std::int32_t left = 1;  // codes still free at the current length
        for (int len = 1; len <= max_bits; ++len) {
            left = 2 * left - count_[len];
            used += count_[len];
            if (left < 0) return "over-subscribed (more codes than the lengths allow)";
        }
        if (left > 0 && !(allow_sparse && used <= 1 && count_[1] == used))
            return "incomplete (the lengths leave codes unused)";
        // Symbols ordered by code length, then by value: their canonical codes are consecutive.
        std::array<std::uint16_t, max_bits + 2> offset{};
        for (int len = 1; len <= max_bits; ++len) offset[len + 1] = offset[len] + count_[len];
        std::array<std::uint16_t, literal_length_symbols> codes{};
        canonical_codes(lengths, std::span(codes).first(lengths.size()));
        for (std::size_t s = 0; s < lengths.size(); ++s) {
            const int len = lengths[s];
            if (len == 0) continue;
            symbols_[offset[len]++] = static_cast<std::uint16_t>(s);
            if (len > fast_bits) continue;
            // The table is indexed by the next bits as they arrive, i.e. by the bit-reversed
            // code; every entry whose low `len` bits match gets the symbol.
            for (std::uint32_t i = codes[s]; i < (1u << fast_bits); i += 1u << len)
                fast_[i] = static_cast<std::uint16_t>(s << 4 | static_cast<std::uint32_t>(len));
        }
        return "";
    }

    // The next symbol, or -1 for a bit pattern that is no code. Needs max_bits buffered bits.
    int decode(BitReader& in) const {
        const std::uint16_t e = fast_[in.peek(fast_bits)];
        if (e != 0) {
            in.consume(e & 15);
            return e >> 4;
        }
        // Walk the lengths: codes of length `len` are [first, first + count) (section 3.2.2).
        const std::uint32_t bits = in.peek(max_bits);
        std::int32_t code = 0, first = 0, index = 0;
        for (int len = 1; len <= max_bits; ++len) {
            code |= static_cast<std::int32_t>((bits >> (len - 1)) & 1);
            const std::int32_t n = count_[len];
            if (code - first < n) {
                in.consume(len);
                return symbols_[static_cast<std::size_t>(index + code - first)];
            }
            index += n;
            first = (first + n) << 1;
            code <<= 1;
        }
        return -1;
    }

  private:
    std::array<std::uint16_t, 1 << fast_bits> fast_{};  // symbol << 4 | length; 0: look further
    std::array<std::uint16_t, max_bits + 1> count_{};
    std::array<std::uint16_t, literal_length_symbols> symbols_{};
};

class Inflater {
  public:
    Inflater(std::span<const unsigned char> in, std::span<unsigned char> out)
        : in_(in, 2), out_(out), expected_(out.size()) {}

    void run() {
        bool last = false;
        while (!last) {
            in_.refill();
            block_start_ = in_.byte_position();
            last = in_.bits(1) != 0;
            const std::uint32_t type = in_.bits(2);
            if (type == 0) {
                stored_block();
            } else if (type == 1) {
                fixed_codes();
                codes_block();
            } else if (type == 2) {
                dynamic_codes();
                codes_block();
            } else {
                fail(block_start_,
                     "block type 3 is reserved (expected 0 stored, 1 fixed or 2 dynamic)");
            }
        }
        const std::size_t pos = in_.align_to_byte();
        if (pos + 4 > in_.size())
            fail(in_.size(), "zlib stream is truncated: the Adler-32 checksum is missing");
        const unsigned char* p = in_.data() + pos;
        const std::uint32_t stored =
            std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
        if (written_ != expected_) {
            fail(pos, "data inflates to " + std::to_string(written_) + " bytes, expected " +
                          std::to_string(expected_));
        }
        const std::uint32_t computed = adler32(out_);
        if (stored != computed) {
            fail(pos, "Adler-32 checksum is " + hex(stored) + ", the data's is " + hex(computed));
        }
    }

  private:
    [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
        // Past the end the reader supplies zero bits; whatever they decode to, the real problem
        // is the missing data, and no offset may point past the stream (found by fuzzing).
        if (in_.overrun())
            throw ZlibError(in_.size(), "zlib stream is truncated inside a compressed block");
        throw ZlibError(std::min(offset, in_.size()), message);
    }
    static std::string hex(std::uint32_t v) {
        char buf[12];
        static const char digits[] = "0123456789abcdef";
        buf[0] = '0';
        buf[1] = 'x';
        for (int k = 0; k < 8; ++k) buf[2 + k] = digits[(v >> (28 - 4 * k)) & 15];
        return std::string(buf, 10);
    }
    void check_truncated() const {
        if (in_.overrun()) fail(in_.size(), "zlib stream is truncated inside a compressed block");
    }

    // Section 3.2.4: LEN and its one's complement NLEN, then LEN raw bytes.
    void stored_block() {
        const std::size_t pos = in_.align_to_byte();
        if (pos + 4 > in_.size())
            fail(in_.size(), "zlib stream is truncated in a stored block's length");
        const unsigned char* p = in_.data() + pos;
        const std::uint32_t len = p[0] | std::uint32_t{p[1]} << 8;
        const std::uint32_t nlen = p[2] | std::uint32_t{p[3]} << 8;
        if ((len ^ 0xffff) != nlen) {
            fail(pos, "stored block length " + std::to_string(len) +
                          " does not match its complement " + std::to_string(nlen));
        }
        if (len > in_.size() - pos - 4) {
            fail(in_.size(), "zlib stream is truncated: stored block of " + std::to_string(len) +
                                 " bytes has only " + std::to_string(in_.size() - pos - 4));
        }
        if (len > expected_ - written_) overflow(pos);
        if (len > 0) std::memcpy(out_.data() + written_, p + 4, len);  // data() may be null when empty
        written_ += len;
        in_.skip_bytes_to(pos + 4 + len);
    }

    [[noreturn]] void overflow(std::size_t pos) const {
        fail(pos,
             "data inflates to more than the expected " + std::to_string(expected_) + " bytes");
    }

    void fixed_codes() {
        std::array<std::uint8_t, literal_length_symbols> lit{};
        for (int s = 0; s < literal_length_symbols; ++s)
            lit[s] = static_cast<std::uint8_t>(fixed_literal_length(s));
        std::array<std::uint8_t, 32> dist{};
        dist.fill(fixed_distance_length);
        literal_.build(lit, false);
        distance_.build(dist, false);
    }

    // Section 3.2.7: HLIT, HDIST, HCLEN, the code length code, then the run-length coded
    // lengths of both codes.
    void dynamic_codes() {
        in_.refill();
        const int hlit = static_cast<int>(in_.bits(5)) + 257;
        const int hdist = static_cast<int>(in_.bits(5)) + 1;
        const int hclen = static_cast<int>(in_.bits(4)) + 4;
        if (hlit > 286)
            fail(block_start_, "dynamic block has " + std::to_string(hlit) +
                                   " literal/length codes, at most 286");
        if (hdist > distance_symbols)
            fail(block_start_,
                 "dynamic block has " + std::to_string(hdist) + " distance codes, at most 30");
        std::array<std::uint8_t, code_length_symbols> cl_lengths{};
        in_.refill();
        for (int i = 0; i < hclen; ++i)
            cl_lengths[code_length_order[i]] = static_cast<std::uint8_t>(in_.bits(3));
        check_truncated();
        Huffman cl;
        if (std::string e = cl.build(cl_lengths, false); !e.empty())
            fail(block_start_, "code length code is " + e);

        std::array<std::uint8_t, 286 + 30> lengths{};
        const int total = hlit + hdist;
        for (int i = 0; i < total;) {
            in_.refill();
            const std::size_t at = in_.byte_position();
            const int sym = cl.decode(in_);
            if (sym < 0) fail(at, "invalid code in the code lengths");
            if (sym < 16) {
                lengths[i++] = static_cast<std::uint8_t>(sym);
                continue;
            }
            std::uint8_t value = 0;
            int repeat = 0;
            if (sym == 16) {
                if (i == 0) fail(at, "code length repeat (16) with no previous length");
                value = lengths[i - 1];
                repeat = 3 + static_cast<int>(in_.bits(2));
            } else if (sym == 17) {
                repeat = 3 + static_cast<int>(in_.bits(3));
            } else {
                repeat = 11 + static_cast<int>(in_.bits(7));
            }
            if (i + repeat > total) {
                fail(at, "code length repeat runs past the " + std::to_string(total) +
                             " lengths of the block");
            }
            for (int k = 0; k < repeat; ++k) lengths[i++] = value;
        }
        check_truncated();
        if (lengths[end_of_block] == 0)
            fail(block_start_, "dynamic block has no end-of-block code");
        if (std::string e = literal_.build(std::span(lengths).first(hlit), true); !e.empty())
            fail(block_start_, "literal/length code is " + e);
        if (std::string e = distance_.build(std::span(lengths).subspan(hlit, hdist), true);
            !e.empty())
            fail(block_start_, "distance code is " + e);
    }

    // Section 3.2.5: literals, and <length, backward distance> pairs, up to end-of-block.
    void codes_block() {
        unsigned char* out = out_.data();
        for (;;) {
            in_.refill();  // 56 bits: enough for a length code, its extra bits, a distance and its
                           // extra bits
            const std::size_t at = in_.byte_position();
            const int sym = literal_.decode(in_);
            if (sym < 256) {
                if (sym < 0) fail(at, "invalid literal/length code");
                check_truncated();
                if (written_ == expected_) overflow(at);
                out[written_++] = static_cast<unsigned char>(sym);
                continue;
            }
            if (sym == end_of_block) {
                check_truncated();
                return;
            }
            if (sym > 285) fail(at, "invalid length symbol " + std::to_string(sym));
            const int li = sym - 257;
            const std::size_t length = length_base[li] + in_.bits(length_extra[li]);
            const int dsym = distance_.decode(in_);
            if (dsym < 0) fail(at, "invalid distance code");
            if (dsym >= distance_symbols)
                fail(at, "invalid distance symbol " + std::to_string(dsym));
            const std::size_t dist = distance_base[dsym] + in_.bits(distance_extra[dsym]);
            check_truncated();
            if (dist > written_) {
                fail(at, "distance " + std::to_string(dist) +
                             " reaches back before the start of the data (" +
                             std::to_string(written_) + " bytes written)");
            }
            if (length > expected_ - written_) overflow(at);
            unsigned char* d = out + written_;
            const unsigned char* s = d - dist;
            if (dist >= 8 && length + 8 <= expected_ - written_) {
                // Eight bytes at a time: with dist >= 8 no piece overlaps the one being written.
                for (std::size_t k = 0; k < length; k += 8) std::memcpy(d + k, s + k, 8);
            } else {
                for (std::size_t k = 0; k < length; ++k) d[k] = s[k];
            }
            written_ += length;
        }
    }

    BitReader in_;
    std::span<unsigned char> out_;
    std::size_t expected_;
    std::size_t written_ = 0;
    std::size_t block_start_ = 0;
    Huffman literal_, distance_;
};

}  // namespace

void zlib_decompress_into(std::span<const unsigned char> in, std::span<unsigned char> out) {
    // RFC 1950 section 2.2: CMF (method and window), FLG (check bits, FDICT, level).
    if (in.size() < 2)
        throw ZlibError(in.size(), "zlib stream is truncated: the 2-byte header is missing");
    const unsigned cmf = in[0], flg = in[1];
    if ((cmf & 15) != 8)
        throw ZlibError(
            0, "zlib compression method is " + std::to_string(cmf & 15) + ", expected 8 (deflate)");
    if ((cmf >> 4) > 7)
        throw ZlibError(
            0, "zlib window size 2^" + std::to_string((cmf >> 4) + 8) + " is larger than 32 KiB");
    if ((cmf * 256 + flg) % 31 != 0)
        throw ZlibError(1, "zlib header check bits (FCHECK) are wrong");
    if (flg & 0x20) throw ZlibError(1, "zlib preset dictionary (FDICT) is not allowed");
    Inflater(in, out).run();
}

std::vector<unsigned char> zlib_decompress(std::span<const unsigned char> in,
                                           std::size_t expected_size) {
    std::vector<unsigned char> out(expected_size);
    zlib_decompress_into(in, out);
    return out;
}

}  // namespace hdrtone::io
