// SPDX-License-Identifier: MIT
// The one table of formats: name, extensions, sniffer, reader, writer.

#include <algorithm>
#include <array>
#include <cctype>

#include "hdrtone/error.hpp"
#include "io/formats.hpp"

namespace hdrtone {

namespace {

constexpr std::array<std::string_view, 2> netpbm_extensions{".ppm", ".pnm"};
constexpr std::array<std::string_view, 2> rgbe_extensions{".hdr", ".pic"};
constexpr std::array<std::string_view, 1> pfm_extensions{".pfm"};
constexpr std::array<std::string_view, 1> bmp_extensions{".bmp"};

constexpr std::array<std::string_view, 1> png_extensions{".png"};

const std::array<Format, 5> table{{
    {"ppm", "netpbm P1-P6; HDR as the assignment's P3 with #MAX= (c = 2^30), LDR with c = 255",
     netpbm_extensions, io::sniff_netpbm, io::read_netpbm, io::write_netpbm},
    {"rgbe", "Radiance RGBE (HDR); writes new-style RLE, -Y N +X M", rgbe_extensions,
     io::sniff_rgbe, io::read_rgbe, io::write_rgbe},
    {"pfm", "Portable Float Map (HDR, bit-exact floats); writes little-endian RGB",
     pfm_extensions, io::sniff_pfm, io::read_pfm, io::write_pfm},
    {"bmp", "Windows BMP (LDR); writes 24-bit uncompressed", bmp_extensions, io::sniff_bmp,
     io::read_bmp, io::write_bmp},
    {"png", "PNG; reads every colour type and bit depth; writes 8- or 16-bit (--bits), grey or palette when lossless",
     png_extensions, io::sniff_png, io::read_png, io::write_png},
}};

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

}  // namespace

std::span<const Format> formats() { return table; }

const Format* find_format(std::string_view name) {
    for (const Format& f : table)
        if (f.name == name) return &f;
    return nullptr;
}

const Format& format_for_path(const std::filesystem::path& path) {
    const std::string ext = lower(path.extension().string());
    for (const Format& f : table)
        for (std::string_view e : f.extensions)
            if (e == ext) return f;
    std::string supported;
    for (const Format& f : table)
        for (std::string_view e : f.extensions) supported += (supported.empty() ? "" : ", ") + std::string(e);
    throw UsageError(path.string() + ": cannot tell the output format from the extension " +
                     (ext.empty() ? std::string("(none)") : "\"" + ext + "\"") +
                     "; supported: " + supported);
}

}  // namespace hdrtone
