// SPDX-License-Identifier: MIT
#pragma once
// A zlib stream (RFC 1950) inflated a piece at a time, in constant memory (the 32 KiB window
// and a block of input), for readers that stream rows (the PNG row reader). zlib_decompress
// (deflate.hpp) stays the fast path for whole images; this one gives the same errors (ZlibError
// with the same offset and message) for the same stream.
//
//   ZlibReader z(source, compressed_size, inflated_size);
//   z.read(first_row);  z.read(next_row);  ...  z.finish();   // the Adler-32 and the size

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "io/deflate.hpp"

namespace hdrtone::io {

class ZlibReader {
  public:
    // Fills the span with the next compressed bytes and returns how many (0: no more).
    using Source = std::function<std::size_t(std::span<unsigned char>)>;
    // `stream_size`: the compressed bytes the source holds; `expected_size`: what the stream
    // must inflate to.
    ZlibReader(Source source, std::uint64_t stream_size, std::uint64_t expected_size);

    // The next out.size() inflated bytes; throws ZlibError.
    void read(std::span<unsigned char> out);
    // After the last read: the stream must end here, with a matching Adler-32.
    void finish();

  private:
    // A canonical Huffman code (RFC 1951 section 3.2.2): codes of up to fast_bits bits by a
    // table of the next fast_bits input bits (symbol << 4 | length; 0: a longer code, or none),
    // longer ones a bit at a time by length from how many codes each length has and the symbols
    // in code order.
    static constexpr int fast_bits = 9;
    struct Code {
        std::array<std::uint16_t, 16> count{};
        std::array<std::uint16_t, 288> symbol{};
        std::array<std::uint16_t, 1 << fast_bits> fast{};
    };
    enum class State { header, between_blocks, stored, codes, done };

    [[noreturn]] void fail(std::uint64_t offset, const std::string& message) const;
    void check_truncated() const;
    bool overrun() const { return bit_position() > stream_size_ * 8; }
    std::uint64_t bit_position() const { return loaded_ * 8 - count_; }
    std::uint64_t byte_position() const { return bit_position() / 8; }

    void refill();  // at least 57 bits buffered (zeros past the end of the input)
    std::uint32_t bits(int n);
    std::uint64_t align_to_byte();
    unsigned char next_byte();  // from a byte boundary, bypassing the bit buffer

    void check_header();
    void start_block();
    void dynamic_codes();
    static std::string build(Code& code, std::span<const std::uint8_t> lengths, bool allow_sparse);
    // The next symbol of `code`, or -1 for a bit pattern that is no code (nothing consumed).
    int decode(const Code& code);
    // Inflates until `need` bytes wait in the window after `taken_`, or the stream ends.
    void produce(std::size_t need);
    void symbol();
    void stored_bytes();
    void end_of_stream();
    [[noreturn]] void overflow(std::uint64_t pos) const;
    void put(unsigned char byte);

    Source source_;
    std::uint64_t stream_size_, expected_;
    std::vector<unsigned char> input_;
    std::size_t input_pos_ = 0, input_end_ = 0;
    std::uint64_t loaded_ = 0;  // input bytes moved into the bit buffer (padding included)
    std::uint64_t buffer_ = 0;
    int count_ = 0;

    State state_ = State::header;
    bool last_ = false;
    std::uint64_t block_start_ = 0;
    std::uint32_t stored_left_ = 0;
    Code literal_, distance_;
    const Code* literal_code_ = nullptr;
    const Code* distance_code_ = nullptr;

    // The inflated bytes: the last 32 KiB (the window), then those not yet read.
    std::vector<unsigned char> window_;
    std::size_t taken_ = 0;
    std::size_t summed_ = 0;  // window bytes already in adler_
    std::uint64_t written_ = 0;
    std::uint32_t adler_ = 1;
};

}  // namespace hdrtone::io
