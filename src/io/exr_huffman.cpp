// SPDX-License-Identifier: MIT
// OpenEXR's Huffman coder (see exr_huffman.hpp for the stream layout). The decoder looks up
// codes of up to 14 bits in one table and finds longer ones by their canonical ranges, one
// range per length, so a hostile table cannot make a lookup cost more than 44 comparisons.

#include "io/exr_huffman.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <string>

#include "io/bytes.hpp"
#include "io/exr_codec.hpp"

namespace hdrtone::io::exr {

namespace {

constexpr int short_zero_run = 59;  // 59..62: runs of 2..5 unused symbols
constexpr int long_zero_run = 63;   // followed by 8 bits: runs of 6..261
constexpr int shortest_long_run = 2 + long_zero_run - short_zero_run;
constexpr int longest_long_run = 255 + shortest_long_run;
constexpr int fast_bits = 14;
constexpr std::size_t header_bytes = 20;

std::string num(std::uint64_t v) { return std::to_string(v); }

// Writes bits most significant first.
class BitWriter {
  public:
    explicit BitWriter(std::vector<unsigned char>& out) : out_(out) {}
    void put(std::uint64_t bits, int n) {  // n <= 64, bits < 2^n
        if (n > 32) {
            put(bits >> 32, n - 32);
            bits &= 0xffffffffu;
            n = 32;
        }
        acc_ = (acc_ << n) | bits;
        count_ += n;
        while (count_ >= 8) {
            count_ -= 8;
            out_.push_back(static_cast<unsigned char>(acc_ >> count_));
        }
    }
    int pending() const { return count_; }
    void flush() {
        if (count_ > 0) out_.push_back(static_cast<unsigned char>(acc_ << (8 - count_)));
        count_ = 0;
    }

  private:
    std::vector<unsigned char>& out_;
    std::uint64_t acc_ = 0;
    int count_ = 0;
};

// The 64 bits starting at bit `pos` of `data`, most significant first, zeros past the end.
inline std::uint64_t peek64(const unsigned char* data, std::size_t size, std::size_t pos) {
    const std::size_t b = pos >> 3;
    const unsigned s = pos & 7;
    std::uint64_t v;
    unsigned char next;
    if (b + 9 <= size) {
        std::memcpy(&v, data + b, 8);
        if constexpr (std::endian::native == std::endian::little) v = __builtin_bswap64(v);
        next = data[b + 8];
    } else {
        v = 0;
        for (std::size_t i = 0; i < 8; ++i) v = v << 8 | (b + i < size ? data[b + i] : 0);
        next = b + 8 < size ? data[b + 8] : 0;
    }
    return s == 0 ? v : (v << s) | (next >> (8 - s));
}

// Reads `n` (<= 8) bits of the length table.
unsigned table_bits(std::span<const unsigned char> in, std::size_t& bitpos, int n,
                    std::size_t symbol) {
    if (bitpos + n > in.size() * 8) {
        throw CodecError("expected the Huffman code length of symbol " + num(symbol) +
                         ", found the end of the data after " + num(in.size()) + " bytes");
    }
    const std::uint64_t v = peek64(in.data(), in.size(), bitpos);
    bitpos += n;
    return static_cast<unsigned>(v >> (64 - n));
}

}  // namespace

std::vector<std::uint8_t> huffman_code_lengths(std::span<const std::uint64_t> frequencies) {
    struct Node {
        std::uint64_t freq;
        std::uint32_t symbol;  // leaves only
    };
    std::vector<Node> leaves;
    for (std::size_t i = 0; i < frequencies.size(); ++i) {
        if (frequencies[i] != 0) leaves.push_back({frequencies[i], static_cast<std::uint32_t>(i)});
    }
    if (leaves.size() < 2) {
        throw CodecError("expected at least two symbols to build a Huffman code, found " +
                         num(leaves.size()));
    }
    std::sort(leaves.begin(), leaves.end(), [](const Node& a, const Node& b) {
        return a.freq != b.freq ? a.freq < b.freq : a.symbol < b.symbol;
    });
    // Two queues (sorted leaves, internal nodes in creation order, which is sorted too): the
    // tree is built in linear time after the sort, and deterministically.
    const std::size_t k = leaves.size();
    std::vector<std::uint64_t> internal_freq;
    std::vector<std::uint32_t> parent(2 * k - 1);  // node ids: leaves 0..k-1, internal k..
    internal_freq.reserve(k - 1);
    std::size_t i1 = 0, i2 = 0;
    auto take = [&]() -> std::size_t {
        if (i1 < k && (i2 >= internal_freq.size() || leaves[i1].freq <= internal_freq[i2])) {
            return i1++;
        }
        return k + i2++;
    };
    auto freq_of = [&](std::size_t id) { return id < k ? leaves[id].freq : internal_freq[id - k]; };
    for (std::size_t n = 0; n + 1 < k; ++n) {
        const std::size_t a = take();
        const std::size_t b = take();
        const std::size_t id = k + internal_freq.size();
        internal_freq.push_back(freq_of(a) + freq_of(b));
        parent[a] = static_cast<std::uint32_t>(id);
        parent[b] = static_cast<std::uint32_t>(id);
    }
    // Depths from the root (the last node) down: parents have larger ids than children.
    std::vector<std::uint8_t> depth(2 * k - 1, 0);
    for (std::size_t id = 2 * k - 2; id-- > 0;) {
        const unsigned d = depth[parent[id]] + 1u;
        if (d > huffman_max_length) {
            throw CodecError("expected Huffman codes of at most 58 bits, found a code of " +
                             num(d) + " bits");
        }
        depth[id] = static_cast<std::uint8_t>(d);
    }
    std::vector<std::uint8_t> lengths(frequencies.size(), 0);
    for (std::size_t i = 0; i < k; ++i) lengths[leaves[i].symbol] = depth[i];
    return lengths;
}

namespace {

// huffman_canonical_codes into `codes` (resized to lengths.size()), for the decoder to reuse.
void canonical_codes(std::span<const std::uint8_t> lengths, std::vector<std::uint64_t>& codes) {
    std::array<std::uint64_t, huffman_max_length + 1> count{};
    for (std::uint8_t l : lengths) {
        if (l > huffman_max_length) {
            throw CodecError("expected Huffman code lengths of at most 58, found " + num(l));
        }
        ++count[l];
    }
    // Longest codes first, from 0; each block of codes must start at or after the end of the
    // previous (longer) block, compared at 58 bits, or a shorter code would be a prefix.
    std::array<std::uint64_t, huffman_max_length + 1> next{};
    std::uint64_t c = 0, previous_end = 0;
    for (int l = huffman_max_length; l >= 1; --l) {
        next[l] = c;
        if (count[l] != 0) {
            if (c + count[l] > (std::uint64_t{1} << l) ||
                (c << (huffman_max_length - l)) < previous_end) {
                throw CodecError("expected Huffman code lengths that form a prefix code, found " +
                                 num(count[l]) + " codes of " + num(l) +
                                 " bits that do not fit beside the longer ones");
            }
            previous_end = (c + count[l]) << (huffman_max_length - l);
        }
        c = (c + count[l]) >> 1;
    }
    codes.resize(lengths.size());
    for (std::size_t i = 0; i < lengths.size(); ++i) codes[i] = lengths[i] != 0 ? next[lengths[i]]++ : 0;
}

}  // namespace

std::vector<std::uint64_t> huffman_canonical_codes(std::span<const std::uint8_t> lengths) {
    std::vector<std::uint64_t> codes;
    canonical_codes(lengths, codes);
    return codes;
}

void huffman_pack_lengths(std::span<const std::uint8_t> lengths, std::size_t im, std::size_t iM,
                          std::vector<unsigned char>& out) {
    BitWriter w(out);
    for (std::size_t i = im; i <= iM; ++i) {
        const int l = lengths[i];
        if (l == 0) {
            int run = 1;
            while (i < iM && run < longest_long_run && lengths[i + 1] == 0) {
                ++i;
                ++run;
            }
            if (run >= shortest_long_run) {
                w.put(long_zero_run, 6);
                w.put(static_cast<unsigned>(run - shortest_long_run), 8);
                continue;
            }
            if (run >= 2) {
                w.put(static_cast<unsigned>(short_zero_run + run - 2), 6);
                continue;
            }
        }
        w.put(static_cast<unsigned>(l), 6);
    }
    w.flush();
}

void huffman_unpack_lengths(std::span<const unsigned char> in, std::size_t& pos, std::size_t im,
                            std::size_t iM, std::span<std::uint8_t> lengths) {
    if (lengths.size() != huffman_symbols || im > iM || iM >= huffman_symbols) {
        throw CodecError(
            "expected a Huffman code length table of symbols im <= iM < 65537, found " + num(im) +
            ".." + num(iM) + " for " + num(lengths.size()) + " lengths");
    }
    std::fill(lengths.begin(), lengths.end(), std::uint8_t{0});
    if (pos > in.size()) throw CodecError("expected the Huffman code length table inside the data");
    std::size_t bitpos = pos * 8;
    for (std::size_t i = im; i <= iM; ++i) {
        const unsigned l = table_bits(in, bitpos, 6, i);
        std::size_t run = 0;
        if (l == long_zero_run) {
            run = table_bits(in, bitpos, 8, i) + shortest_long_run;
        } else if (l >= short_zero_run) {
            run = l - short_zero_run + 2;
        } else {
            lengths[i] = static_cast<std::uint8_t>(l);
            continue;
        }
        if (run > iM + 1 - i) {
            throw CodecError("expected a run of unused Huffman symbols ending by symbol " +
                             num(iM) + ", found a run of " + num(run) + " from symbol " + num(i));
        }
        i += run - 1;  // those lengths stay 0
    }
    pos = (bitpos + 7) / 8;
}

void huffman_compress(std::span<const std::uint16_t> words, std::vector<unsigned char>& out) {
    if (words.empty()) throw CodecError("expected words to Huffman-compress, found none");
    std::vector<std::uint64_t> freq(huffman_symbols, 0);
    for (std::uint16_t w : words) ++freq[w];
    std::size_t im = 0;
    while (freq[im] == 0) ++im;
    std::size_t iM = 65535;
    while (freq[iM] == 0) --iM;
    const std::size_t rlc = iM + 1;  // the run symbol, one past the largest word
    freq[rlc] = 1;
    const std::vector<std::uint8_t> lengths = huffman_code_lengths(freq);
    const std::vector<std::uint64_t> codes = huffman_canonical_codes(lengths);

    const std::size_t header_at = out.size();
    out.resize(header_at + header_bytes, 0);
    huffman_pack_lengths(lengths, im, rlc, out);
    const std::size_t table_bytes = out.size() - header_at - header_bytes;
    const std::size_t data_at = out.size();
    out.reserve(out.size() + words.size());  // typical data is a fraction of 2 bytes per word

    BitWriter w(out);
    auto send = [&](std::uint16_t s, unsigned repeats) {  // s, then `repeats` more copies
        const int ls = lengths[s], lr = lengths[rlc];
        if (ls + lr + 8 < ls * static_cast<int>(repeats)) {
            w.put(codes[s], ls);
            w.put(codes[rlc], lr);
            w.put(repeats, 8);
        } else {
            for (unsigned r = 0; r <= repeats; ++r) w.put(codes[s], ls);
        }
    };
    std::uint16_t s = words[0];
    unsigned repeats = 0;
    for (std::size_t i = 1; i < words.size(); ++i) {
        if (words[i] == s && repeats < 255) {
            ++repeats;
        } else {
            send(s, repeats);
            repeats = 0;
        }
        s = words[i];
    }
    send(s, repeats);
    const std::uint64_t nbits = (out.size() - data_at) * 8 + static_cast<unsigned>(w.pending());
    w.flush();
    if (nbits > 0xffffffffu) {
        throw CodecError("expected a Huffman stream below 2^32 bits, found " + num(nbits));
    }
    const std::uint32_t fields[5] = {
        static_cast<std::uint32_t>(im), static_cast<std::uint32_t>(rlc),
        static_cast<std::uint32_t>(table_bytes), static_cast<std::uint32_t>(nbits), 0};
    for (int f = 0; f < 5; ++f) {
        for (int b = 0; b < 4; ++b) {
            out[header_at + 4 * f + b] = static_cast<unsigned char>(fields[f] >> (8 * b));
        }
    }
}

void huffman_decompress(std::span<const unsigned char> in, std::span<std::uint16_t> out) {
    if (in.size() < header_bytes) {
        throw CodecError("expected a Huffman header of 20 bytes, found " + num(in.size()));
    }
    const std::uint32_t im = load_le32(in.data());
    const std::uint32_t iM = load_le32(in.data() + 4);
    const std::uint32_t nbits = load_le32(in.data() + 12);
    if (im >= huffman_symbols || iM >= huffman_symbols || im > iM) {
        throw CodecError("expected Huffman symbol range im <= iM < 65537, found im " + num(im) +
                         ", iM " + num(iM));
    }
    // The tables are per thread and reused (PIZ decodes a block of 32 lines per call): fresh
    // ones cost 0.7 MB of allocation and zero fill each time.
    thread_local std::vector<std::uint8_t> lengths(huffman_symbols);
    std::size_t pos = header_bytes;
    huffman_unpack_lengths(in, pos, im, iM, lengths);
    if (nbits > (in.size() - pos) * 8) {
        throw CodecError("expected " + num((nbits + 7) / 8) + " bytes of Huffman codes, found " +
                         num(in.size() - pos));
    }
    thread_local std::vector<std::uint64_t> codes;
    canonical_codes(lengths, codes);

    // Codes of up to 14 bits: one entry (symbol << 6 | length) per 14-bit prefix.
    thread_local std::vector<std::uint32_t> fast;
    fast.assign(std::size_t{1} << fast_bits, 0);
    // Longer codes: per length, the first code, how many, and where their symbols start in
    // `long_symbols` (sorted by length, then symbol, as the canonical order assigns them).
    struct LongRange {
        int length;
        std::uint64_t first, count;
        std::size_t offset;
    };
    std::array<std::uint64_t, huffman_max_length + 1> long_count{};
    for (std::size_t s = im; s <= iM; ++s) {
        const int l = lengths[s];
        if (l == 0) continue;
        if (l <= fast_bits) {
            const std::uint64_t first = codes[s] << (fast_bits - l);
            const std::uint64_t n = std::uint64_t{1} << (fast_bits - l);
            const std::uint32_t entry =
                static_cast<std::uint32_t>(s) << 6 | static_cast<unsigned>(l);
            std::fill_n(fast.begin() + static_cast<std::ptrdiff_t>(first), n, entry);
        } else {
            ++long_count[l];
        }
    }
    std::vector<LongRange> ranges;
    std::vector<std::uint32_t> long_symbols;
    {
        std::array<std::size_t, huffman_max_length + 1> at{};
        std::size_t total = 0;
        for (int l = fast_bits + 1; l <= huffman_max_length; ++l) {
            if (long_count[l] == 0) continue;
            at[l] = total;
            ranges.push_back({l, 0, long_count[l], total});
            total += long_count[l];
        }
        long_symbols.resize(total);
        std::array<bool, huffman_max_length + 1> seen{};
        for (std::size_t s = im; s <= iM; ++s) {
            const int l = lengths[s];
            if (l <= fast_bits) continue;
            if (!seen[l]) {  // the first symbol of a length has its smallest code
                seen[l] = true;
                for (LongRange& r : ranges) {
                    if (r.length == l) r.first = codes[s];
                }
            }
            long_symbols[at[l]++] = static_cast<std::uint32_t>(s);
        }
    }

    const unsigned char* data = in.data() + pos;
    const std::size_t data_size = (std::size_t{nbits} + 7) / 8;
    const std::uint32_t rlc = iM;
    const std::size_t n = out.size();

    // A 64-bit window on the stream, most significant bit next, refilled 8 bytes at a time
    // (zeros past the end; every code is checked against nbits before it is used).
    std::uint64_t acc = 0;
    int avail = 0;  // valid bits in acc
    std::size_t byte_pos = 0;
    auto refill = [&] {  // afterwards avail >= 56
        if (byte_pos + 8 <= data_size) {
            std::uint64_t v;
            std::memcpy(&v, data + byte_pos, 8);
            if constexpr (std::endian::native == std::endian::little) v = __builtin_bswap64(v);
            acc |= v >> avail;  // bits past the whole bytes taken are loaded again next time
            const int take = (63 - avail) >> 3;
            byte_pos += static_cast<std::size_t>(take);
            avail += 8 * take;
        } else {
            while (avail <= 56) {
                const std::uint64_t byte = byte_pos < data_size ? data[byte_pos] : 0;
                acc |= byte << (56 - avail);
                avail += 8;
                ++byte_pos;
            }
        }
    };
    auto seek = [&](std::size_t bit) {
        acc = 0;
        avail = 0;
        byte_pos = bit >> 3;
        refill();
        acc <<= bit & 7;
        avail -= static_cast<int>(bit & 7);
    };

    std::size_t bit = 0, o = 0;
    while (bit < nbits) {
        if (avail < 32) refill();  // >= 14 bits for the table, most codes and runs
        const std::uint32_t entry = fast[acc >> (64 - fast_bits)];
        int len;
        std::uint32_t symbol;
        if (entry != 0) {
            len = static_cast<int>(entry & 63);
            symbol = entry >> 6;
        } else {
            const std::uint64_t v = peek64(data, data_size, bit);  // all 58 bits, rarely needed
            len = 0;
            symbol = 0;
            for (const LongRange& r : ranges) {
                const std::uint64_t c = v >> (64 - r.length);
                if (c >= r.first && c - r.first < r.count) {
                    len = r.length;
                    symbol = long_symbols[r.offset + (c - r.first)];
                    break;
                }
            }
            if (len == 0) {
                throw CodecError("expected a Huffman code at bit " + num(bit) +
                                 ", found bits that start no code of the table");
            }
        }
        if (bit + static_cast<std::size_t>(len) > nbits) {
            throw CodecError("expected a Huffman code of " + num(len) + " bits at bit " + num(bit) +
                             ", found the end of the " + num(nbits) + "-bit stream");
        }
        bit += static_cast<std::size_t>(len);
        if (len <= avail) {
            acc <<= len;
            avail -= len;
        } else {
            seek(bit);
        }
        if (symbol == rlc) {
            if (bit + 8 > nbits) {
                throw CodecError("expected an 8-bit run length at bit " + num(bit) +
                                 ", found the end of the " + num(nbits) + "-bit stream");
            }
            if (avail < 8) refill();
            const std::size_t repeats = acc >> 56;
            acc <<= 8;
            avail -= 8;
            bit += 8;
            if (o == 0)
                throw CodecError("expected a value before the first Huffman run, found none");
            if (repeats > n - o) {
                throw CodecError("expected at most " + num(n) + " Huffman values, found a run to " +
                                 num(o + repeats));
            }
            std::fill_n(out.begin() + static_cast<std::ptrdiff_t>(o), repeats, out[o - 1]);
            o += repeats;
        } else {
            if (o == n) {
                throw CodecError("expected " + num(n) + " Huffman values, found more before bit " +
                                 num(bit) + " of " + num(nbits));
            }
            out[o++] = static_cast<std::uint16_t>(symbol);
        }
    }
    if (o != n) {
        throw CodecError("expected " + num(n) + " Huffman values, found " + num(o));
    }
}

}  // namespace hdrtone::io::exr
