// SPDX-License-Identifier: MIT
// libFuzzer target for the readers, one binary for every entry of the format table:
//   read_fuzzer --format=NAME ...   the bytes go straight to that format's reader
//   read_fuzzer --format=auto ...   the bytes go through decode_image's sniffing (the default)
//   read_fuzzer --list-formats      prints the table's names (fuzz/run.sh runs one target each)
//   read_fuzzer --rows ...          the bytes go to a temporary file read by open_row_reader, the
//                                   streamed path (issue 16), and by read_image
//   read_fuzzer --list-row-formats  the names of the formats with a row reader
// libFuzzer ignores flags that start with "--", so they reach LLVMFuzzerInitialize.
// A new format in the table is fuzzed without new code.
//
// Besides "no crash, no leak, no undefined behaviour", whatever decodes must:
//   - respect max_pixels, and
//   - survive every writer: encode_image in each format (HDR and LDR range), and the result
//     must decode again to the same size with only finite values (no NaN or Inf in a file).
// With --rows, the row reader must agree with read_image on the same file: both read it, with
// the same size and the same values (bit for bit), or both refuse it with the same message.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

#include <unistd.h>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/stream.hpp"
#include "io/row_io.hpp"

namespace {

const hdrtone::Format* target = nullptr;  // nullptr: sniff with decode_image
constexpr std::uint64_t max_pixels = std::uint64_t{1} << 20;
constexpr std::uint64_t round_trip_pixels = std::uint64_t{1} << 12;

[[noreturn]] void fail(const std::string& what) {
    std::fprintf(stderr, "read_fuzzer: %s\n", what.c_str());
    std::abort();
}

void round_trip(const hdrtone::Image& image) {
    for (const hdrtone::Format& f : hdrtone::formats()) {
        if (!f.can_write()) continue;  // a read-only format has no writer to check
        for (hdrtone::Range range : {hdrtone::Range::hdr, hdrtone::Range::ldr}) {
            const hdrtone::WriteOptions options{.range = range};
            std::vector<unsigned char> bytes = hdrtone::encode_image(image, f, options);
            hdrtone::LoadedImage again;
            try {
                again = hdrtone::decode_image(bytes, "<round trip>");
            } catch (const hdrtone::Error& e) {
                fail(std::string(f.name) + " writer output does not decode: " + e.what());
            }
            if (again.image.width() != image.width() || again.image.height() != image.height())
                fail(std::string(f.name) + " writer changed the size");
            for (float v : again.image.values())
                if (!std::isfinite(v)) fail(std::string(f.name) + " writer wrote a non-finite value");
        }
    }
}

// --rows: the temporary file the bytes are written to (made once, rewritten for each input).
std::string rows_path;

// The memory the streamed path may use: what the command line would allow a row reader (its
// memory does not grow with the height; a width beyond this is refused like --max-memory).
constexpr std::uint64_t max_stream_bytes = std::uint64_t{256} << 20;

void write_rows_file(std::span<const unsigned char> bytes) {
    std::FILE* f = std::fopen(rows_path.c_str(), "wb");
    if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::fclose(f) != 0)
        fail("cannot write " + rows_path);
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every row of the file through the row reader, in bands whose height follows the input's
// first byte (1 to 8 rows), against read_image of the same file.
void check_rows(std::span<const unsigned char> bytes) {
    write_rows_file(bytes);
    hdrtone::ReadOptions stream_options;  // as stream_file: no pixel bound, memory checked below
    stream_options.max_pixels = UINT64_MAX;
    stream_options.max_memory = 0;
    const int band_rows = bytes.empty() ? 1 : 1 + bytes[0] % 8;
    hdrtone::Image whole_rows;
    std::string row_error;
    bool streamed = false;
    try {
        std::unique_ptr<hdrtone::io::RowReader> reader = hdrtone::io::open_row_reader(rows_path, stream_options);
        if (!reader) return;  // read in memory only: the other targets fuzz that
        const int w = reader->width(), h = reader->height();
        if (w <= 0 || h <= 0) fail("row reader with an empty size");
        if (hdrtone::stream_bytes(w) > max_stream_bytes) return;
        const bool compare = static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) <= max_pixels;
        if (compare) whole_rows = hdrtone::Image(w, h);
        hdrtone::Image band;
        int y = 0;
        for (int n; (n = reader->read_rows(band, band_rows)) > 0; y += n) {
            if (n > band_rows || band.height() != n || band.width() != w || y + n > h)
                fail("row reader band of " + std::to_string(n) + " rows breaks its contract");
            if (compare)
                for (int r = 0; r < n; ++r)
                    std::memcpy(whole_rows.row(y + r).data(), band.row(r).data(), sizeof(float) * 3 * w);
        }
        if (y != h) fail("row reader ended after " + std::to_string(y) + " of " + std::to_string(h) + " rows");
        if (!compare) return;
        streamed = true;
    } catch (const hdrtone::Error& e) {
        row_error = e.what();
        if (row_error.find('\n') != std::string::npos) fail("multi-line row reader error: " + row_error);
        if (row_error.rfind(rows_path, 0) != 0) fail("row reader error does not name the file: " + row_error);
    }
    hdrtone::LoadedImage loaded;
    try {
        loaded = hdrtone::read_image(rows_path, {.max_pixels = max_pixels});
    } catch (const hdrtone::Error& e) {
        if (streamed) fail(std::string("row reader reads a file read_image refuses: ") + e.what());
        if (e.what() != row_error)
            fail("errors differ: row reader \"" + row_error + "\", read_image \"" + e.what() + "\"");
        return;
    }
    if (!streamed) fail("row reader refuses a file read_image reads: " + row_error);
    const hdrtone::Image& img = loaded.image;
    if (img.width() != whole_rows.width() || img.height() != whole_rows.height()) fail("sizes differ");
    const std::span<const float> a = img.values(), b = whole_rows.values();
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!same_bits(a[i], b[i]))
            fail("value " + std::to_string(i) + " differs: read_image " + std::to_string(a[i]) + ", rows " +
                 std::to_string(b[i]));
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
    for (int i = 1; i < *argc; ++i) {
        std::string_view a = (*argv)[i];
        if (a == "--list-row-formats") {
            for (const hdrtone::Format& f : hdrtone::formats())
                if (f.row_reader) std::printf("%.*s\n", int(f.name.size()), f.name.data());
            std::exit(0);
        }
        if (a == "--rows") {
            char name[] = "/tmp/hdrtone-rows-fuzz-XXXXXX";
            const int fd = mkstemp(name);
            if (fd < 0) fail("cannot make a temporary file");
            close(fd);
            rows_path = name;
            std::atexit([] { std::remove(rows_path.c_str()); });
        }
        if (a == "--list-formats") {
            for (const hdrtone::Format& f : hdrtone::formats())
                if (f.can_read()) std::printf("%.*s\n", int(f.name.size()), f.name.data());
            std::exit(0);
        }
        if (a.rfind("--format=", 0) == 0) {
            std::string_view name = a.substr(9);
            if (name == "auto") continue;
            target = hdrtone::find_format(name);
            if (!target) {
                std::fprintf(stderr, "read_fuzzer: no format \"%.*s\"\n", int(name.size()), name.data());
                std::exit(2);
            }
        }
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::span<const unsigned char> bytes(data, size);
    if (!rows_path.empty()) {
        check_rows(bytes);
        return 0;
    }
    const hdrtone::ReadOptions options{.max_pixels = max_pixels};
    hdrtone::LoadedImage loaded;
    try {
        loaded = target ? target->read(bytes, "fuzz", options) : hdrtone::decode_image(bytes, "fuzz", options);
    } catch (const hdrtone::Error& e) {
        const std::string_view what = e.what();
        if (what.find('\n') != std::string_view::npos) fail("multi-line error: " + std::string(what));
        if (what.rfind("fuzz", 0) != 0) fail("error does not name the file: " + std::string(what));
        return 0;
    }
    // Anything else (std::bad_alloc, std::length_error, UsageError...) escapes and libFuzzer
    // reports it as a crash: readers must throw hdrtone::Error for bad input.
    const hdrtone::Image& img = loaded.image;
    if (img.empty() || img.pixel_count() > max_pixels) fail("decoded size breaks the limits");
    if (img.pixel_count() <= round_trip_pixels) round_trip(img);
    return 0;
}
