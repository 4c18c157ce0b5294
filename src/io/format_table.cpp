// SPDX-License-Identifier: MIT
// The one table of formats: name, extensions, sniffer, and the capabilities each has (reader,
// writer, whole-file fast path, header-only read, its own write options).

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>

#include "core/param_decl.hpp"
#include "hdrtone/error.hpp"
#include "io/exr.hpp"
#include "io/formats.hpp"
#include "io/png_rows.hpp"
#include "io/row_io.hpp"

namespace hdrtone {

namespace {

constexpr std::array<std::string_view, 2> netpbm_extensions{".ppm", ".pnm"};
constexpr std::array<std::string_view, 2> rgbe_extensions{".hdr", ".pic"};
constexpr std::array<std::string_view, 1> pfm_extensions{".pfm"};
constexpr std::array<std::string_view, 1> bmp_extensions{".bmp"};
constexpr std::array<std::string_view, 1> png_extensions{".png"};
constexpr std::array<std::string_view, 1> exr_extensions{".exr"};

// Streamed PNG outputs are RGB: the layout is written before the first row, so the grey or
// palette forms write_png picks after seeing every code are not open to them (same pixels).
std::unique_ptr<io::RowWriter> png_rgb_row_writer(const io::RowWriterSetup& setup) {
    return io::make_png_row_writer(setup);
}

// "" when `text` is a colour resolution in [1, 2^63 - 1] (beyond what a double holds exactly,
// so it is parsed from the text), else what was expected.
std::string check_resolution(std::string_view text) {
    std::uint64_t c = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), c);
    if (ec != std::errc() || end != text.data() + text.size() || c == 0 || c > 0x7fffffffffffffffULL)
        return "an integer in [1, 2^63 - 1]";
    return {};
}

const ParamSpec resolution_spec = [] {
    ParamSpec p{.name = "resolution",
                .type = ParamType::text,
                .help = "colour resolution c of HDR PPM output",
                .auto_default = "2^30 (P3), 65535 (P6)",
                .text_syntax = "c",
                .check_text = check_resolution};
    p.assign = [](void* options, const ParamValues& values, const ParamSpec& self) {
        const std::string& text = values.text(self.name);
        std::uint64_t c = 0;
        if (!text.empty()) std::from_chars(text.data(), text.data() + text.size(), c);
        static_cast<WriteOptions*>(options)->netpbm.resolution = c;
    };
    p.owner = &decl::type_tag<WriteOptions>;
    return p;
}();

const std::array<ParamSpec, 2> netpbm_params{
    param<&WriteOptions::netpbm, &NetpbmWriteOptions::binary>(
        {.name = "binary", .help = "PPM: write binary P6 instead of plain P3"}),
    resolution_spec,
};

constexpr std::array<std::string_view, 2> bits_choices{"8", "16"};
const std::array<ParamSpec, 1> png_params{[] {
    ParamSpec p{.name = "bits", .type = ParamType::choice, .help = "PNG: bits per sample",
                .choices = bits_choices, .default_choice = "8"};
    p.assign = [](void* options, const ParamValues& values, const ParamSpec& self) {
        static_cast<WriteOptions*>(options)->png.bits = values.choice(self.name) == "16" ? 16 : 8;
    };
    p.owner = &decl::type_tag<WriteOptions>;
    return p;
}()};

// In ExrWriteOptions' enum orders.
constexpr std::array<std::string_view, 5> exr_compressions{"none", "rle", "zips", "zip", "piz"};
constexpr std::array<std::string_view, 2> exr_types{"half", "float"};
const std::array exr_write_params{
    param<&WriteOptions::exr, &ExrWriteOptions::compression>(
        {.name = "compression", .help = "OpenEXR: block compression", .choices = exr_compressions}),
    param<&WriteOptions::exr, &ExrWriteOptions::type>(
        {.name = "exr-type", .help = "OpenEXR: sample type (half: 16-bit, rounded to nearest even)",
         .choices = exr_types}),
};
const std::array exr_read_params{
    ParamSpec{.name = "part", .type = ParamType::text,
              .help = "OpenEXR: the part to read, by number (0-based) or name",
              .auto_default = "the first part with R, G, B or Y", .text_syntax = "N|NAME"},
    ParamSpec{.name = "layer", .type = ParamType::text,
              .help = "OpenEXR: the layer to read (channels LAYER.R, LAYER.G, LAYER.B)",
              .auto_default = "the base layer", .text_syntax = "NAME"},
    param<&ReadOptions::exr, &ExrReadOptions::display_window>(
        {.name = "display-window", .help = "OpenEXR: the display window, zero outside the data window"}),
};

const std::array<Format, 6> table{{
    {.name = "ppm",
     .description = "netpbm P1-P6; HDR as the assignment's P3 with #MAX= (c = 2^30), LDR with c = 255",
     .extensions = netpbm_extensions, .sniff = io::sniff_netpbm, .read = io::read_netpbm,
     .write = io::write_netpbm, .read_file = io::read_netpbm_file, .write_params = netpbm_params,
     .row_reader = io::netpbm_row_reader, .row_writer = io::netpbm_row_writer,
     .row_writer_needs_max = io::netpbm_needs_max},
    {.name = "rgbe", .description = "Radiance RGBE (HDR); writes new-style RLE, -Y N +X M",
     .extensions = rgbe_extensions, .sniff = io::sniff_rgbe, .read = io::read_rgbe, .write = io::write_rgbe,
     .row_reader = io::rgbe_row_reader, .row_writer = io::rgbe_row_writer},
    {.name = "pfm", .description = "Portable Float Map (HDR, bit-exact floats); writes little-endian RGB",
     .extensions = pfm_extensions, .sniff = io::sniff_pfm, .read = io::read_pfm, .write = io::write_pfm,
     .read_file = io::read_pfm_file, .row_reader = io::pfm_row_reader, .row_writer = io::pfm_row_writer},
    {.name = "bmp", .description = "Windows BMP (LDR); writes 24-bit uncompressed",
     .extensions = bmp_extensions, .sniff = io::sniff_bmp, .read = io::read_bmp, .write = io::write_bmp,
     .ldr = true},
    {.name = "png",
     .description = "PNG; reads every colour type and bit depth; writes 8- or 16-bit (--bits), grey or palette when lossless",
     .extensions = png_extensions, .sniff = io::sniff_png, .read = io::read_png, .write = io::write_png,
     .write_params = png_params, .ldr = true, .row_writer = png_rgb_row_writer},
    {.name = "exr",
     .description = "OpenEXR; reads scanline and tiled, multi-part, every compression but DWA/HTJ2K; writes "
                    "scanline half or float (--exr-type), NONE/RLE/ZIPS/ZIP/PIZ (--compression)",
     .extensions = exr_extensions, .sniff = io::sniff_exr, .read = io::read_exr, .write = io::write_exr,
     .read_info = io::read_exr_info, .read_params = exr_read_params, .write_params = exr_write_params,
     .row_reader = io::exr_row_reader, .row_writer = io::exr_row_writer},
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
        if (f.can_write())
            for (std::string_view e : f.extensions)
                if (e == ext) return f;
    std::string supported;
    for (const Format& f : table)
        if (f.can_write())
            for (std::string_view e : f.extensions) supported += (supported.empty() ? "" : ", ") + std::string(e);
    throw UsageError(path.string() + ": cannot tell the output format from the extension " +
                     (ext.empty() ? std::string("(none)") : "\"" + ext + "\"") +
                     "; supported: " + supported);
}

}  // namespace hdrtone
