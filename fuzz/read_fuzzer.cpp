// SPDX-License-Identifier: MIT
// libFuzzer target for the readers, one binary for every entry of the format table:
//   read_fuzzer --format=NAME ...   the bytes go straight to that format's reader
//   read_fuzzer --format=auto ...   the bytes go through decode_image's sniffing (the default)
//   read_fuzzer --list-formats      prints the table's names (fuzz/run.sh runs one target each)
// libFuzzer ignores flags that start with "--", so they reach LLVMFuzzerInitialize.
// A new format in the table is fuzzed without new code.
//
// Besides "no crash, no leak, no undefined behaviour", whatever decodes must:
//   - respect max_pixels, and
//   - survive every writer: encode_image in each format (HDR and LDR range), and the result
//     must decode again to the same size with only finite values (no NaN or Inf in a file).

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"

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

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
    for (int i = 1; i < *argc; ++i) {
        std::string_view a = (*argv)[i];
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
