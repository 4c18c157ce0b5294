// SPDX-License-Identifier: MIT
// INFLATE (RFC 1951) inside a zlib stream (RFC 1950). Every field is checked: the zlib header,
// block types, stored lengths, code length sets (over-subscribed or incomplete), symbols,
// distances, the output size and the Adler-32. The output buffer has exactly the expected size
// and nothing is ever written past it.
//
// Speed comes from a table decoder (one look-up of the next 10 bits gives a literal, a length
// with its base and extra bits, or a subtable for longer codes) and from a fast loop that runs
// while at least 8 input bytes and a longest match plus 8 bytes of output room remain: there a
// refill is one unaligned load, and matches are copied in 8-byte words. Near either end a
// checked loop takes over, with the same errors.

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <utility>
#include <string>

#include "io/checksum.hpp"
#include "io/deflate.hpp"
#include "io/deflate_tables.hpp"
#include "io/huffman_build.hpp"

namespace hdrtone::io {

namespace {

using namespace deflate;

inline std::uint64_t load_le64(const unsigned char* p) {
    std::uint64_t word = 0;
    if constexpr (std::endian::native == std::endian::little) {
        std::memcpy(&word, p, 8);
    } else {
        for (int k = 7; k >= 0; --k) word = word << 8 | p[k];
    }
    return word;
}

// Bits are packed starting with the least significant bit of each byte (RFC 1951 section
// 3.1.1). The buffer holds at least 56 bits after refill(); past the end of the input it is
// padded with zeros, and overrun() tells when any padding was actually consumed.
class BitReader {
  public:
    BitReader(std::span<const unsigned char> in, std::size_t start)
        : data_(in.data()), size_(in.size()), next_(start) {}

    // True while a refill can load a whole word of real input.
    bool fast() const { return next_ + 8 <= size_; }
    // Only when fast(): bits above count_ already hold the same upcoming bytes, so OR-ing them
    // again is harmless; only whole bytes are counted as loaded.
    void refill_fast() {
        buffer_ |= load_le64(data_ + next_) << count_;
        next_ += static_cast<std::size_t>((63 - count_) >> 3);
        count_ |= 56;
    }
    void refill() {
        if (fast()) {
            refill_fast();
            return;
        }
        while (count_ <= 56) {
            const std::uint64_t byte = next_ < size_ ? data_[next_] : 0;
            buffer_ |= byte << count_;
            ++next_;
            count_ += 8;
        }
    }
    std::uint64_t buffer() const { return buffer_; }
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

// One table entry: value << 16 | kind << 12 | extra << 4 | length, where `length` is the
// number of code bits this entry accounts for (for a subtable pointer: the main table's bits),
// `extra` the extra bits that follow (or a subtable's index bits) and `value` a literal, a
// length or distance base, or a subtable's first index.
// `unused`: a symbol the format reserves (literal/length 286-287, distance 30-31), value = it.
enum Kind : std::uint32_t { invalid = 0, literal = 1, length = 2, end = 3, subtable = 4, unused = 5 };
constexpr std::uint32_t entry(std::uint32_t value, Kind kind, std::uint32_t extra,
                              std::uint32_t length) {
    return value << 16 | std::uint32_t{kind} << 12 | extra << 4 | length;
}
constexpr std::uint32_t entry_length(std::uint32_t e) { return e & 15; }
constexpr std::uint32_t entry_extra(std::uint32_t e) { return (e >> 4) & 31; }
constexpr Kind entry_kind(std::uint32_t e) { return static_cast<Kind>((e >> 12) & 15); }
constexpr std::uint32_t entry_value(std::uint32_t e) { return e >> 16; }

// What each symbol of an alphabet decodes to.
using SymbolMeaning = std::uint32_t (*)(std::size_t symbol);
std::uint32_t literal_length_meaning(std::size_t s) {
    if (s < 256) return entry(static_cast<std::uint32_t>(s), literal, 0, 0);
    if (s == end_of_block) return entry(0, end, 0, 0);
    if (s > 285) return entry(static_cast<std::uint32_t>(s), unused, 0, 0);
    return entry(length_base[s - 257], length, length_extra[s - 257], 0);
}
std::uint32_t distance_meaning(std::size_t s) {
    if (s >= distance_symbols) return entry(static_cast<std::uint32_t>(s), unused, 0, 0);
    return entry(distance_base[s], length, distance_extra[s], 0);
}

// A canonical Huffman code (RFC 1951 section 3.2.2) decoded by a table of the first
// `main_bits` bits, whose entries for longer codes point to subtables of the remaining bits.
template <int main_bits>
class Huffman {
  public:
    // Builds the code of `lengths`; returns an error text, or "" when the lengths are usable.
    // `allow_sparse`: an empty code, or one code of length one, is accepted (RFC 1951 allows
    // one distance code of one bit; zlib accepts the same for literal/length codes). Bit
    // patterns that are no code decode to an invalid entry.
    std::string build(std::span<const std::uint8_t> lengths, bool allow_sparse,
                      SymbolMeaning meaning) {
        std::array<std::uint16_t, max_bits + 1> count{};
        for (std::uint8_t l : lengths) ++count[l];
        count[0] = 0;
        int used = 0;
        std::int32_t left = 1;  // codes still free at the current length
        for (int len = 1; len <= max_bits; ++len) {
            left = 2 * left - count[len];
            used += count[len];
            if (left < 0) return "over-subscribed (more codes than the lengths allow)";
        }
        if (left > 0 && !(allow_sparse && used <= 1 && count[1] == used))
            return "incomplete (the lengths leave codes unused)";
        std::array<std::uint16_t, literal_length_symbols> codes{};
        canonical_codes(lengths, std::span(codes).first(lengths.size()));
        constexpr std::uint32_t main_size = 1u << main_bits, main_mask = main_size - 1;
        std::fill(table_.begin(), table_.begin() + main_size, entry(0, invalid, 0, 0));
        // The longest code behind each main-table prefix sets the size of its subtable.
        std::array<std::uint8_t, main_size> longest{};
        for (std::size_t s = 0; s < lengths.size(); ++s)
            if (lengths[s] > main_bits)
                longest[codes[s] & main_mask] =
                    std::max(longest[codes[s] & main_mask], lengths[s]);
        std::uint32_t next = main_size;
        for (std::uint32_t p = 0; p < main_size; ++p) {
            if (longest[p] == 0) continue;
            const std::uint32_t bits = longest[p] - main_bits;
            // A complete code needs at most 1332 entries for 286 symbols (zlib's "enough").
            if (next + (1u << bits) > table_.size()) return "too deep for the decoding table";
            table_[p] = entry(next, subtable, bits, main_bits);
            std::fill(table_.begin() + next, table_.begin() + next + (1u << bits),
                      entry(0, invalid, 0, 0));
            next += 1u << bits;
        }
        for (std::size_t s = 0; s < lengths.size(); ++s) {
            const std::uint32_t len = lengths[s];
            if (len == 0) continue;
            const std::uint32_t code = codes[s];  // bit-reversed: indexed by bits as they arrive
            if (len <= main_bits) {
                const std::uint32_t e = meaning(s) | len;
                for (std::uint32_t i = code; i < main_size; i += 1u << len) table_[i] = e;
                continue;
            }
            const std::uint32_t head = table_[code & main_mask];
            const std::uint32_t base = entry_value(head), sub_bits = entry_extra(head);
            const std::uint32_t rest = len - main_bits, e = meaning(s) | rest;
            for (std::uint32_t i = code >> main_bits; i < (1u << sub_bits); i += 1u << rest)
                table_[base + i] = e;
        }
        return "";
    }

    // The entry of the next code in `bits` (at least max_bits valid bits), after consuming its
    // code bits from `in`; entry_kind() is invalid for a bit pattern that is no code.
    std::uint32_t decode(BitReader& in) const {
        std::uint32_t e = table_[in.buffer() & ((1u << main_bits) - 1)];
        if (entry_kind(e) == subtable) {
            in.consume(main_bits);
            e = table_[entry_value(e) + (in.buffer() & ((1u << entry_extra(e)) - 1))];
        }
        in.consume(static_cast<int>(entry_length(e)));
        return e;
    }

  private:
    std::array<std::uint32_t, (1u << main_bits) + 2048> table_{};
};

using LiteralCode = Huffman<10>;
using DistanceCode = Huffman<8>;

// The fixed codes of section 3.2.6, built once.
struct FixedCodes {
    LiteralCode literal;
    DistanceCode distance;
    FixedCodes() {
        std::array<std::uint8_t, literal_length_symbols> lit{};
        for (int s = 0; s < literal_length_symbols; ++s)
            lit[s] = static_cast<std::uint8_t>(fixed_literal_length(s));
        std::array<std::uint8_t, 32> dist{};
        dist.fill(fixed_distance_length);
        literal.build(lit, false, literal_length_meaning);
        distance.build(dist, false, distance_meaning);
    }
};
const FixedCodes& fixed_codes() {
    static const FixedCodes codes;
    return codes;
}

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
                codes_block(fixed_codes().literal, fixed_codes().distance);
            } else if (type == 2) {
                dynamic_codes();
                codes_block(literal_, distance_);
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
        DistanceCode cl;  // 7-bit codes: the main table alone decodes them
        if (std::string e = cl.build(cl_lengths, false,
                                     [](std::size_t s) {
                                         return entry(static_cast<std::uint32_t>(s), literal, 0, 0);
                                     });
            !e.empty())
            fail(block_start_, "code length code is " + e);

        std::array<std::uint8_t, 286 + 30> lengths{};
        const int total = hlit + hdist;
        read_code_lengths(
            lengths, total,
            [&] {
                in_.refill();
                const std::size_t at = in_.byte_position();
                const std::uint32_t e = cl.decode(in_);
                return std::pair{entry_kind(e) == invalid ? -1 : static_cast<int>(entry_value(e)), at};
            },
            [&](int n) { return in_.bits(n); }, [&](std::size_t at, const std::string& m) { fail(at, m); });
        check_truncated();
        if (lengths[end_of_block] == 0)
            fail(block_start_, "dynamic block has no end-of-block code");
        if (std::string e = literal_.build(std::span(lengths).first(hlit), true,
                                           literal_length_meaning);
            !e.empty())
            fail(block_start_, "literal/length code is " + e);
        if (std::string e = distance_.build(std::span(lengths).subspan(hlit, hdist), true,
                                            distance_meaning);
            !e.empty())
            fail(block_start_, "distance code is " + e);
    }

    // Copies a match of `length` bytes from `dist` back; the caller has checked both.
    static void copy_match(unsigned char* d, std::size_t dist, std::size_t length, bool slack) {
        const unsigned char* s = d - dist;
        if (slack && dist >= 8) {
            // Eight bytes at a time: with dist >= 8 no word overlaps the one being written; the
            // caller guarantees 8 bytes of room after the match for the last word's overshoot.
            for (std::size_t k = 0; k < length; k += 8) std::memcpy(d + k, s + k, 8);
        } else if (dist == 1) {
            std::memset(d, *s, length);
        } else {
            for (std::size_t k = 0; k < length; ++k) d[k] = s[k];
        }
    }

    [[noreturn]] void bad_literal(std::size_t at, std::uint32_t e) const {
        if (entry_kind(e) == unused)
            fail(at, "invalid length symbol " + std::to_string(entry_value(e)));
        fail(at, "invalid literal/length code");
    }
    [[noreturn]] void bad_distance_code(std::size_t at, std::uint32_t e) const {
        if (entry_kind(e) == unused)
            fail(at, "invalid distance symbol " + std::to_string(entry_value(e)));
        fail(at, "invalid distance code");
    }
    [[noreturn]] void bad_distance(std::size_t at, std::size_t dist) const {
        fail(at, "distance " + std::to_string(dist) +
                     " reaches back before the start of the data (" + std::to_string(written_) +
                     " bytes written)");
    }

    // Section 3.2.5: literals, and <length, backward distance> pairs, up to end-of-block.
    void codes_block(const LiteralCode& literal_code, const DistanceCode& distance_code) {
        unsigned char* out = out_.data();
        // The fast loop: 8 input bytes for each refill, and room for the longest match plus a
        // word, so neither end needs a check per symbol. 56 buffered bits hold a length code
        // (15), its extra bits (5), a distance code (15) and its extra bits (13).
        constexpr std::size_t out_margin = max_match + 8;
        while (in_.fast() && expected_ - written_ >= out_margin) {
            in_.refill_fast();
            const std::uint64_t at_bits = in_.bit_position();
            std::uint32_t e = literal_code.decode(in_);
            const Kind kind = entry_kind(e);
            if (kind == literal) {
                out[written_++] = static_cast<unsigned char>(entry_value(e));
                continue;
            }
            const std::size_t at = static_cast<std::size_t>(at_bits / 8);
            if (kind != length) {
                if (kind == end) return;
                bad_literal(at, e);
            }
            const std::size_t len = entry_value(e) + in_.peek(static_cast<int>(entry_extra(e)));
            in_.consume(static_cast<int>(entry_extra(e)));
            e = distance_code.decode(in_);
            if (entry_kind(e) != length) bad_distance_code(at, e);
            const std::size_t dist = entry_value(e) + in_.peek(static_cast<int>(entry_extra(e)));
            in_.consume(static_cast<int>(entry_extra(e)));
            if (dist > written_) bad_distance(at, dist);
            copy_match(out + written_, dist, len, true);
            written_ += len;
        }
        // The checked loop near the ends of the input or the output.
        for (;;) {
            in_.refill();
            const std::size_t at = in_.byte_position();
            std::uint32_t e = literal_code.decode(in_);
            const Kind kind = entry_kind(e);
            if (kind == literal) {
                check_truncated();
                if (written_ == expected_) overflow(at);
                out[written_++] = static_cast<unsigned char>(entry_value(e));
                continue;
            }
            if (kind == end) {
                check_truncated();
                return;
            }
            if (kind != length) bad_literal(at, e);
            const std::size_t len = entry_value(e) + in_.bits(static_cast<int>(entry_extra(e)));
            e = distance_code.decode(in_);
            if (entry_kind(e) != length) bad_distance_code(at, e);
            const std::size_t dist = entry_value(e) + in_.bits(static_cast<int>(entry_extra(e)));
            check_truncated();
            if (dist > written_) bad_distance(at, dist);
            if (len > expected_ - written_) overflow(at);
            copy_match(out + written_, dist, len, len + 8 <= expected_ - written_);
            written_ += len;
        }
    }

    BitReader in_;
    std::span<unsigned char> out_;
    std::size_t expected_;
    std::size_t written_ = 0;
    std::size_t block_start_ = 0;
    LiteralCode literal_;
    DistanceCode distance_;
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
