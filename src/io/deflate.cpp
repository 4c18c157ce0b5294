// SPDX-License-Identifier: MIT
// DEFLATE compressor (RFC 1951) for one piece of a zlib stream (deflate_stream.cpp makes the
// stream): LZ77 over a 32 KiB window with hash chains, greedy or lazy matching by level, and per
// block the smallest of a stored, a fixed-code and a dynamic-code block. The piece and the 32 KiB
// before it are in memory, so positions index that window directly.

#include "io/deflate_piece.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

#include "io/deflate_tables.hpp"
#include "io/huffman_build.hpp"

namespace hdrtone::io {

namespace {

using namespace deflate;

// How hard each level searches, with zlib's trade-offs: stop looking when a match is `nice`
// long, follow at most `chain` candidates (a quarter once the current match is `good`), and
// with lazy matching only look for a better match at the next byte while the current one is
// shorter than `lazy` (for greedy levels, `lazy` caps the matches whose bytes enter the hash).
struct LevelConfig {
    int good, lazy, nice, chain;
    bool lazy_matching;
};
constexpr std::array<LevelConfig, 10> level_configs{{
    {0, 0, 0, 0, false},
    {4, 4, 8, 4, false},
    {4, 5, 16, 8, false},
    {4, 6, 32, 32, false},
    {4, 4, 16, 16, true},
    {8, 16, 32, 32, true},
    // Level 6 (PNG, EXR ZIP): the walk of the chain is most of the CPU time, so the second look
    // of a lazy match (best >= `good` = 4, not zlib's 8) follows a quarter of it; the bytes this
    // costs on filtered PNG rows are in bench/results/2026-12-18_deflate2.md.
    {4, 16, 128, 128, true},
    {8, 32, 128, 256, true},
    {32, 128, 258, 1024, true},
    {32, 258, 258, 4096, true},
}};

constexpr int hash_bits = 15;
constexpr std::uint32_t window_mask = window_size - 1;
// Matches of 3 bytes this far back cost more bits than three literals (zlib's TOO_FAR).
constexpr std::uint32_t too_far = 4096;
// Symbols per block: enough to amortise a dynamic header, few enough to adapt to the data.
constexpr std::size_t block_symbols = 16384;

// One LZ77 symbol: a literal (dist == 0, value = the byte) or a match (value = its length).
struct Symbol {
    std::uint16_t dist;
    std::uint16_t value;
};

// Length 3..258 -> length code index 0..28 (code 257 + index), section 3.2.5.
constexpr std::array<std::uint8_t, max_match + 1> make_length_codes() {
    std::array<std::uint8_t, max_match + 1> t{};
    for (int c = 0; c < 29; ++c) {
        const int end = c == 28 ? max_match + 1 : length_base[c + 1];
        for (int l = length_base[c]; l < end && l <= max_match; ++l)
            t[l] = static_cast<std::uint8_t>(c);
    }
    t[max_match] = 28;  // 258 has its own code, not 227 + 31 from code 284
    return t;
}
constexpr auto length_codes = make_length_codes();

// Distance 1..32768 -> distance code, by a direct table for 1..256 and by (dist - 1) >> 7 above.
constexpr std::array<std::uint8_t, 512> make_distance_codes() {
    std::array<std::uint8_t, 512> t{};
    for (int c = 0; c < 30; ++c) {
        const int end = c == 29 ? 32769 : distance_base[c + 1];
        for (int d = distance_base[c]; d < end; ++d) {
            if (d <= 256)
                t[d - 1] = static_cast<std::uint8_t>(c);
            else
                t[256 + ((d - 1) >> 7)] = static_cast<std::uint8_t>(c);
        }
    }
    return t;
}
constexpr auto distance_codes = make_distance_codes();
inline int distance_code(std::uint32_t d) {
    return d <= 256 ? distance_codes[d - 1] : distance_codes[256 + ((d - 1) >> 7)];
}

// LSB-first bit packing (section 3.1.1) into a byte vector through a 64-bit buffer: put() adds
// bits, flush() stores the whole bytes with one 8-byte write. Up to 56 bits may be put between
// flushes; reserve() makes room for the bytes of a block before it is written.
class BitWriter {
  public:
    explicit BitWriter(std::vector<unsigned char>& out) : out_(out), pos_(out.size()) {}
    ~BitWriter() { out_.resize(pos_); }
    void reserve(std::size_t bytes) {
        if (out_.size() < pos_ + bytes + 8) out_.resize(std::max(2 * out_.size(), pos_ + bytes + 8));
    }
    void put(std::uint32_t bits, int n) {
        buffer_ |= std::uint64_t{bits} << count_;
        count_ += n;
    }
    void flush() {
        std::uint64_t word = buffer_;
        if constexpr (std::endian::native == std::endian::big) word = byteswap(word);
        std::memcpy(out_.data() + pos_, &word, 8);
        pos_ += static_cast<std::size_t>(count_ >> 3);
        buffer_ >>= count_ & ~7;
        count_ &= 7;
    }
    // Pads with zero bits to a byte boundary and empties the buffer.
    void align() {
        reserve(0);
        flush();
        if (count_ > 0) ++pos_;
        count_ = 0;
        buffer_ = 0;
    }
    // Raw bytes; only after align().
    void bytes(const unsigned char* p, std::size_t n) {
        reserve(n);
        if (n > 0) std::memcpy(out_.data() + pos_, p, n);
        pos_ += n;
    }

  private:
    static std::uint64_t byteswap(std::uint64_t v) {
        std::uint64_t r = 0;
        for (int k = 0; k < 8; ++k) r = r << 8 | ((v >> (8 * k)) & 0xff);
        return r;
    }
    std::vector<unsigned char>& out_;
    std::size_t pos_;
    std::uint64_t buffer_ = 0;
    int count_ = 0;
};

struct Code {
    std::array<std::uint16_t, literal_length_symbols> bits{};  // reversed, ready for put()
    std::array<std::uint8_t, literal_length_symbols> lengths{};
};

void make_code(Code& c, int n) {
    canonical_codes(std::span(c.lengths).first(n), std::span(c.bits).first(n));
}

// Encodes the blocks of one segment.
class BlockWriter {
  public:
    explicit BlockWriter(BitWriter& out) : out_(out) {
        for (int s = 0; s < literal_length_symbols; ++s)
            fixed_literal_.lengths[s] = static_cast<std::uint8_t>(fixed_literal_length(s));
        make_code(fixed_literal_, literal_length_symbols);
        for (int s = 0; s < 30; ++s) fixed_distance_.lengths[s] = fixed_distance_length;
        make_code(fixed_distance_, 30);
    }

    // Writes `symbols`, which encode exactly `raw`, as the cheapest of the three block types.
    void write(std::span<const Symbol> symbols, std::span<const unsigned char> raw, bool final) {
        std::array<std::uint32_t, 286> lit_freq{};
        std::array<std::uint32_t, 30> dist_freq{};
        std::uint64_t extra_bits = 0;
        for (const Symbol& s : symbols) {
            if (s.dist == 0) {
                ++lit_freq[s.value];
                continue;
            }
            const int lc = length_codes[s.value], dc = distance_code(s.dist);
            ++lit_freq[257 + lc];
            ++dist_freq[dc];
            extra_bits += length_extra[lc] + distance_extra[dc];
        }
        lit_freq[end_of_block] = 1;

        Code lit, dist;
        limited_lengths(lit_freq, max_bits, std::span(lit.lengths).first(286));
        limited_lengths(dist_freq, max_bits, std::span(dist.lengths).first(30));
        make_code(lit, 286);
        make_code(dist, 30);
        const Header header = dynamic_header(lit, dist);

        std::uint64_t dynamic_bits = 3 + header.bits + extra_bits, fixed_bits = 3 + extra_bits;
        for (int s = 0; s < 286; ++s) {
            dynamic_bits += std::uint64_t{lit_freq[s]} * lit.lengths[s];
            fixed_bits += std::uint64_t{lit_freq[s]} * fixed_literal_.lengths[s];
        }
        for (int s = 0; s < 30; ++s) {
            dynamic_bits += std::uint64_t{dist_freq[s]} * dist.lengths[s];
            fixed_bits += std::uint64_t{dist_freq[s]} * fixed_distance_length;
        }
        // Stored: per 65535-byte piece, 3 header bits padded to a byte and LEN/NLEN.
        const std::uint64_t pieces = std::max<std::uint64_t>(1, (raw.size() + 65534) / 65535);
        const std::uint64_t stored_bits = 8 * raw.size() + pieces * (8 + 32);

        if (stored_bits <= fixed_bits && stored_bits <= dynamic_bits) {
            stored(raw, final);
        } else if (fixed_bits <= dynamic_bits) {
            out_.reserve(static_cast<std::size_t>(fixed_bits / 8) + 16);
            out_.put(final ? 3 : 2, 3);  // BFINAL, BTYPE = 01 (LSB first)
            symbols_with(symbols, fixed_literal_, fixed_distance_);
        } else {
            out_.reserve(static_cast<std::size_t>(dynamic_bits / 8) + 16);
            out_.put(final ? 5 : 4, 3);  // BTYPE = 10
            write_header(header);
            symbols_with(symbols, lit, dist);
        }
    }

    void stored(std::span<const unsigned char> raw, bool final) {
        out_.reserve(0);
        std::size_t pos = 0;
        do {
            const std::size_t n = std::min<std::size_t>(65535, raw.size() - pos);
            const bool last = final && pos + n == raw.size();
            out_.put(last ? 1 : 0, 3);
            out_.align();
            const unsigned char len[4] = {
                static_cast<unsigned char>(n), static_cast<unsigned char>(n >> 8),
                static_cast<unsigned char>(~n), static_cast<unsigned char>(~n >> 8)};
            out_.bytes(len, 4);
            out_.bytes(raw.data() + pos, n);
            pos += n;
        } while (pos < raw.size());
    }

  private:
    // The run-length coded code lengths of a dynamic block (section 3.2.7).
    struct Header {
        int hlit = 257, hdist = 1, hclen = 4;
        std::vector<std::uint8_t> symbols, extra;  // code length symbols and their extra bits
        Code cl;
        std::uint64_t bits = 0;
    };

    static Header dynamic_header(const Code& lit, const Code& dist) {
        Header h;
        h.hlit = 286;
        while (h.hlit > 257 && lit.lengths[h.hlit - 1] == 0) --h.hlit;
        h.hdist = 30;
        while (h.hdist > 1 && dist.lengths[h.hdist - 1] == 0) --h.hdist;
        std::vector<std::uint8_t> all(lit.lengths.begin(), lit.lengths.begin() + h.hlit);
        all.insert(all.end(), dist.lengths.begin(), dist.lengths.begin() + h.hdist);
        auto emit = [&](int sym, int extra) {
            h.symbols.push_back(static_cast<std::uint8_t>(sym));
            h.extra.push_back(static_cast<std::uint8_t>(extra));
        };
        for (std::size_t i = 0; i < all.size();) {
            const std::uint8_t v = all[i];
            std::size_t run = 1;
            while (i + run < all.size() && all[i + run] == v) ++run;
            i += run;
            if (v == 0) {
                for (; run >= 11; run -= std::min<std::size_t>(run, 138))
                    emit(18, static_cast<int>(std::min<std::size_t>(run, 138) - 11));
                if (run >= 3) {
                    emit(17, static_cast<int>(run - 3));
                    run = 0;
                }
            } else {
                emit(v, 0);
                --run;
                for (; run >= 3; run -= std::min<std::size_t>(run, 6))
                    emit(16, static_cast<int>(std::min<std::size_t>(run, 6) - 3));
            }
            for (; run > 0; --run) emit(v, 0);
        }
        std::array<std::uint32_t, code_length_symbols> freq{};
        for (std::uint8_t s : h.symbols) ++freq[s];
        limited_lengths(freq, max_code_length_bits,
                        std::span(h.cl.lengths).first(code_length_symbols));
        make_code(h.cl, code_length_symbols);
        h.hclen = code_length_symbols;
        while (h.hclen > 4 && h.cl.lengths[code_length_order[h.hclen - 1]] == 0) --h.hclen;
        h.bits = 14 + 3 * static_cast<std::uint64_t>(h.hclen);
        for (std::uint8_t s : h.symbols)
            h.bits += h.cl.lengths[s] + (s == 16 ? 2 : s == 17 ? 3 : s == 18 ? 7 : 0);
        return h;
    }

    void write_header(const Header& h) {
        out_.put(static_cast<std::uint32_t>(h.hlit - 257), 5);
        out_.put(static_cast<std::uint32_t>(h.hdist - 1), 5);
        out_.put(static_cast<std::uint32_t>(h.hclen - 4), 4);
        out_.flush();
        for (int i = 0; i < h.hclen; ++i) {
            out_.put(h.cl.lengths[code_length_order[i]], 3);
            out_.flush();
        }
        for (std::size_t i = 0; i < h.symbols.size(); ++i) {
            const int s = h.symbols[i];
            out_.put(h.cl.bits[s], h.cl.lengths[s]);
            if (s >= 16) out_.put(h.extra[i], s == 16 ? 2 : s == 17 ? 3 : 7);
            out_.flush();
        }
    }

    void symbols_with(std::span<const Symbol> symbols, const Code& lit, const Code& dist) {
        for (const Symbol& s : symbols) {
            if (s.dist == 0) {
                out_.put(lit.bits[s.value], lit.lengths[s.value]);
                out_.flush();
                continue;
            }
            const int lc = length_codes[s.value];
            out_.put(lit.bits[257 + lc], lit.lengths[257 + lc]);
            out_.put(s.value - length_base[lc], length_extra[lc]);
            const int dc = distance_code(s.dist);
            out_.put(dist.bits[dc], dist.lengths[dc]);
            out_.put(s.dist - distance_base[dc], distance_extra[dc]);
            out_.flush();  // at most 7 + 15 + 5 + 15 + 13 bits
        }
        out_.put(lit.bits[end_of_block], lit.lengths[end_of_block]);
        out_.flush();
    }

    BitWriter& out_;
    Code fixed_literal_, fixed_distance_;
};

inline std::uint32_t load32(const unsigned char* p) {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}

// The number of equal bytes at a and b, up to `max`, eight at a time.
inline int match_length(const unsigned char* a, const unsigned char* b, int max) {
    int n = 0;
    for (; n + 8 <= max; n += 8) {
        std::uint64_t x, y;
        std::memcpy(&x, a + n, 8);
        std::memcpy(&y, b + n, 8);
        if (x != y) {
            if constexpr (std::endian::native == std::endian::little)
                return n + std::countr_zero(x ^ y) / 8;
            else
                return n + std::countl_zero(x ^ y) / 8;
        }
    }
    while (n < max && a[n] == b[n]) ++n;
    return n;
}

// LZ77 over one piece; hands full symbol buffers to the block writer. Positions index the
// window (dictionary, then the piece); the dictionary's positions are hashed but not coded.
// Candidates come from a hash of the next four bytes (fewer false candidates than zlib's three;
// matches of three bytes are then only found where four match), checked on four bytes at the
// current best length before they are measured.
class Matcher {
  public:
    Matcher(std::span<const unsigned char> window, std::size_t dictionary,
            const LevelConfig& config, BlockWriter& blocks, bool final)
        : data_(window),
          start_(static_cast<std::uint32_t>(dictionary)),
          config_(config),
          blocks_(blocks),
          final_(final),
          head_(1u << hash_bits, 0),
          prev_(window_size, 0),
          block_start_(dictionary),
          covered_(dictionary) {
        symbols_.reserve(block_symbols);
        const std::uint32_t from = start_ > window_size ? start_ - window_size : 0;
        for (std::uint32_t p = from; p < start_; ++p)
            if (can_hash(p)) insert(p);
    }

    void run() {
        if (config_.lazy_matching)
            lazy();
        else
            greedy();
        flush(final_);
    }

  private:
    static constexpr int hash_bytes = 4;
    std::uint32_t hash(std::uint32_t pos) const {
        return (load32(data_.data() + pos) * 0x9e3779b1u) >> (32 - hash_bits);
    }
    // Adds pos to its chain and returns the previous head (position + 1; 0 for none).
    std::uint32_t insert(std::uint32_t pos) {
        std::uint32_t& h = head_[hash(pos)];
        const std::uint32_t old = h;
        prev_[pos & window_mask] = old;
        h = pos + 1;
        return old;
    }
    bool can_hash(std::uint32_t pos) const {
        return std::size_t{pos} + hash_bytes <= data_.size();
    }

    // The longest match at pos longer than `best`, following the chain from `candidate`;
    // returns its length (0 when none is longer) and sets dist.
    int longest(std::uint32_t pos, std::uint32_t candidate, int best, std::uint32_t& dist) const {
        const int max = static_cast<int>(std::min<std::size_t>(max_match, data_.size() - pos));
        if (best >= max) return 0;
        int chain = best >= config_.good ? config_.chain >> 2 : config_.chain;
        const unsigned char* s = data_.data() + pos;
        const std::uint32_t first = load32(s);
        // The four bytes ending at the current best length (best >= 3, pos + 4 <= size).
        int tail = best - 3;
        std::uint32_t at_tail = load32(s + tail);
        int found = 0;
        while (candidate != 0 && chain-- > 0) {
            const std::uint32_t c = candidate - 1;
            if (pos - c > window_size) break;
            const unsigned char* m = data_.data() + c;
            if (load32(m + tail) == at_tail && load32(m) == first) {
                const int len = match_length(s, m, max);
                if (len > best) {
                    best = found = len;
                    dist = pos - c;
                    if (len >= config_.nice || len >= max) break;
                    tail = std::min(best - 3, max - 4);
                    at_tail = load32(s + tail);
                }
            }
            const std::uint32_t next = prev_[c & window_mask];
            if (next >= candidate) break;  // the slot was reused by a newer position
            candidate = next;
        }
        if (found == min_match && dist > too_far) return 0;
        return found;
    }

    void literal(std::uint32_t pos) { emit({0, data_[pos]}, 1); }
    void match(int length, std::uint32_t dist) {
        emit({static_cast<std::uint16_t>(dist), static_cast<std::uint16_t>(length)},
             static_cast<std::uint32_t>(length));
    }
    void emit(Symbol s, std::uint32_t covers) {
        symbols_.push_back(s);
        covered_ += covers;
        if (symbols_.size() == block_symbols) flush(false);
    }
    void flush(bool final) {
        if (symbols_.empty() && !final) return;
        blocks_.write(symbols_, data_.subspan(block_start_, covered_ - block_start_), final);
        symbols_.clear();
        block_start_ = covered_;
    }

    void greedy() {
        const std::uint32_t end = static_cast<std::uint32_t>(data_.size());
        for (std::uint32_t pos = start_; pos < end;) {
            std::uint32_t dist = 0;
            int len = 0;
            if (can_hash(pos)) {
                const std::uint32_t candidate = insert(pos);
                if (candidate != 0) len = longest(pos, candidate, min_match, dist);
            }
            if (len < min_match) {
                literal(pos++);
                continue;
            }
            match(len, dist);
            if (len <= config_.lazy) {
                for (std::uint32_t p = pos + 1; p < pos + static_cast<std::uint32_t>(len); ++p)
                    if (can_hash(p)) insert(p);
            }
            pos += static_cast<std::uint32_t>(len);
        }
    }

    // Lazy evaluation: a match found at pos is kept only if the match at pos + 1 is not longer;
    // otherwise pos becomes a literal and the decision moves on by one byte.
    void lazy() {
        const std::uint32_t end = static_cast<std::uint32_t>(data_.size());
        int prev_len = 0;
        std::uint32_t prev_dist = 0;
        bool pending = false;  // the byte at pos - 1 is not yet emitted
        for (std::uint32_t pos = start_; pos < end;) {
            int len = 0;
            std::uint32_t dist = 0;
            if (can_hash(pos)) {
                const std::uint32_t candidate = insert(pos);
                if (candidate != 0 && prev_len < config_.lazy)
                    len = longest(pos, candidate, std::max(prev_len, min_match), dist);
            }
            if (prev_len >= min_match && len <= prev_len) {
                match(prev_len, prev_dist);
                const std::uint32_t next = pos - 1 + static_cast<std::uint32_t>(prev_len);
                for (std::uint32_t p = pos + 1; p < next; ++p)
                    if (can_hash(p)) insert(p);
                pos = next;
                pending = false;
                prev_len = 0;
                continue;
            }
            if (pending) literal(pos - 1);
            pending = true;
            prev_len = len;
            prev_dist = dist;
            ++pos;
        }
        if (pending) literal(end - 1);
    }

    std::span<const unsigned char> data_;
    std::uint32_t start_;
    const LevelConfig& config_;
    BlockWriter& blocks_;
    bool final_;
    std::vector<std::uint32_t> head_, prev_;
    std::vector<Symbol> symbols_;
    std::size_t block_start_, covered_;
};

}  // namespace

namespace deflate {

void deflate_piece(std::span<const unsigned char> window, std::size_t dictionary, int level,
                   bool final, std::vector<unsigned char>& out) {
    level = std::clamp(level, 0, 9);
    BitWriter bits(out);
    BlockWriter blocks(bits);
    if (level == 0) {
        blocks.stored(window.subspan(dictionary), final);
        return;  // stored blocks end on a byte boundary
    }
    Matcher(window, dictionary, level_configs[level], blocks, final).run();
    if (!final) blocks.stored({}, false);  // sync flush: an empty stored block
    bits.align();
}

}  // namespace deflate

}  // namespace hdrtone::io
