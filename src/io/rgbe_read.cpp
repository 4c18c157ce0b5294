// SPDX-License-Identifier: MIT
// Radiance RGBE reader (.hdr, .pic), after Greg Ward's "The RADIANCE Picture File Format" and
// the behaviour of Radiance's header.c, resolu.c and color.c:
//   - a text header of lines up to a blank line, the first "#?RADIANCE" (or "#?RGBE");
//     FORMAT=32-bit_rle_rgbe or 32-bit_rle_xyze; EXPOSURE= and COLORCORR= multiply (several
//     lines accumulate), and are divided out so that the values loaded are radiance;
//   - a resolution string, "-Y N +X M" for the usual top-to-bottom, left-to-right order, or
//     any of the eight orientations;
//   - scanlines, each new-style RLE, flat, or old-style RLE, decided per scanline.
// Every scanline is first walked without storing anything, so a broken or lying file is
// rejected before the image is allocated; the checked scanlines are then decoded in parallel.

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include <cstdio>
#include <memory>
#include <optional>

#include "core/primaries.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"
#include "io/formats.hpp"
#include "io/input.hpp"
#include "io/rgbe.hpp"
#include "io/row_io.hpp"

namespace hdrtone::io {

namespace {

struct Header {
    bool xyze = false;
    double exposure = 1.0;                    // product of the usable EXPOSURE values
    std::array<double, 3> colorcorr{1, 1, 1};  // product of the usable COLORCORR values
    bool has_exposure = false, has_colorcorr = false;
    std::string format = "absent (32-bit_rle_rgbe assumed)";
    std::vector<std::pair<std::string, std::string>> others;  // other variables and lines
    bool has_magic = false;               // a "#?" line or a FORMAT= line was seen
    bool has_primaries = false;           // PRIMARIES= with eight usable numbers
    Chromaticities primaries;
    // Orientation (Radiance resolu.h): the first axis is the slow one, scanlines run along the
    // second; "-Y" means top row first, "-X" right column first.
    bool y_major = true, x_decreasing = false, y_decreasing = true;
    std::uint64_t width = 0, height = 0;
    std::string resolution;
    std::size_t resolution_at = 0;
    std::size_t data = 0;  // offset of the first scanline
};

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
}

// Whitespace-separated decimal numbers, all of the text; false when any is not a number.
template <std::size_t N>
bool parse_numbers(std::string_view text, std::array<double, N>& out) {
    for (std::size_t i = 0; i < N; ++i) {
        text = trim(text);
        std::size_t end = 0;
        while (end < text.size() && text[end] != ' ' && text[end] != '\t') ++end;
        if (end == 0) return false;
        auto [p, ec] = std::from_chars(text.data(), text.data() + end, out[i]);
        if (ec != std::errc() || p != text.data() + end) return false;
        text.remove_prefix(end);
    }
    return trim(text).empty();
}

// Reads the header variables up to the blank line; warnings for values Radiance would misuse.
void parse_variables(const Input& in, Header& h, std::vector<std::string>& warnings) {
    const auto* d = reinterpret_cast<const char*>(in.data());
    std::size_t pos = 0;
    for (;;) {
        std::size_t end = pos;
        while (end < in.size() && d[end] != '\n') ++end;
        if (end >= in.size()) {
            in.fail_text(in.size(), "the header does not end: no blank line before the resolution "
                                    "string");
        }
        const std::size_t at = pos;
        std::string_view line = trim(std::string_view(d + pos, end - pos));
        pos = end + 1;
        if (line.empty()) {
            if (!h.has_magic)
                in.fail_text(at, "expected a #?RADIANCE line or a FORMAT= line in the header, found neither");
            break;
        }
        if (line.substr(0, 2) == "#?") h.has_magic = true;  // the magic line, first or after others
        if (line.front() == '#') continue;  // comments, and repeated magic lines
        const std::size_t eq = line.find('=');
        if (eq == std::string_view::npos || line.substr(0, eq).find(' ') != std::string_view::npos) {
            h.others.emplace_back("header line", std::string(line));  // e.g. a command history line
            continue;
        }
        const std::string_view name = line.substr(0, eq), value = trim(line.substr(eq + 1));
        if (name == "FORMAT") {
            h.has_magic = true;
            if (value == "32-bit_rle_xyze") {
                h.xyze = true;
            } else if (value != "32-bit_rle_rgbe") {
                in.fail_text(at, "unsupported FORMAT " + quote(value) +
                                     " (expected 32-bit_rle_rgbe or 32-bit_rle_xyze)");
            }
            h.format = std::string(value);
        } else if (name == "EXPOSURE") {
            std::array<double, 1> e{};
            if (!parse_numbers(value, e) || !std::isfinite(e[0]) || !(e[0] > 0)) {
                warnings.push_back(quote_name(in.path()) + ": EXPOSURE=" + std::string(value) +
                                   " is not a positive number; ignored");
            } else {
                h.exposure *= e[0];
                h.has_exposure = true;
            }
        } else if (name == "COLORCORR") {
            std::array<double, 3> c{};
            if (!parse_numbers(value, c) || !(c[0] > 0 && c[1] > 0 && c[2] > 0) ||
                !std::isfinite(c[0] * c[1] * c[2])) {
                warnings.push_back(quote_name(in.path()) + ": COLORCORR=" + std::string(value) +
                                   " is not three positive numbers; ignored");
            } else {
                for (int k = 0; k < 3; ++k) h.colorcorr[k] *= c[k];
                h.has_colorcorr = true;
            }
        } else if (name == "PRIMARIES") {
            // Eight CIE xy values: red, green, blue, white. All zero (Poly Haven's files) means
            // unspecified: Rec. 709 is assumed, silently.
            std::array<double, 8> p{};
            const bool numbers = parse_numbers(value, p);
            bool zero = numbers;
            for (double v : p) zero = zero && v == 0.0;
            if (zero) {
                h.others.emplace_back(std::string(name), std::string(value) + " (unspecified: Rec. 709 assumed)");
                continue;
            }
            const Chromaticities c{p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]};
            if (!numbers || !to_rec709(c)) {
                warnings.push_back(quote_name(in.path()) + ": PRIMARIES=" + std::string(value) +
                                   " are not eight chromaticities of a colour space; ignored (Rec. 709 assumed)");
                h.others.emplace_back(std::string(name), std::string(value) + " (ignored)");
                continue;
            }
            h.has_primaries = true;
            h.primaries = c;
            h.others.emplace_back(std::string(name), std::string(value));
        } else {
            h.others.emplace_back(std::string(name), std::string(value));
        }
    }
    h.resolution_at = pos;
}

// The resolution string: "[+-][XY] N [+-][XY] M" with two different axes.
void parse_resolution(const Input& in, Header& h) {
    const auto* d = reinterpret_cast<const char*>(in.data());
    std::size_t end = h.resolution_at;
    while (end < in.size() && d[end] != '\n') ++end;
    std::string_view line(d + h.resolution_at, end - h.resolution_at);
    h.resolution = std::string(trim(line));
    auto fail = [&] {
        in.fail_text(h.resolution_at, "expected a resolution string such as \"-Y 512 +X 1024\", got " +
                                          quote(line));
    };
    if (end >= in.size()) fail();
    std::array<std::string_view, 4> tokens;
    std::string_view rest = line;
    for (auto& t : tokens) {
        rest = trim(rest);
        std::size_t n = 0;
        while (n < rest.size() && rest[n] != ' ' && rest[n] != '\t') ++n;
        t = rest.substr(0, n);
        rest.remove_prefix(n);
    }
    if (!trim(rest).empty()) fail();
    auto axis = [&](std::string_view t) {
        if (t.size() != 2 || (t[0] != '+' && t[0] != '-') || (t[1] != 'X' && t[1] != 'Y')) fail();
        return t[1];
    };
    auto size = [&](std::string_view t) {
        std::uint64_t v = 0;
        auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec == std::errc::result_out_of_range)
            in.fail_text(h.resolution_at, "image size " + quote(t) + " is too large");
        if (ec != std::errc() || p != t.data() + t.size()) fail();
        return v;
    };
    const char a0 = axis(tokens[0]), a1 = axis(tokens[2]);
    if (a0 == a1) fail();
    const std::uint64_t n0 = size(tokens[1]), n1 = size(tokens[3]);
    h.y_major = a0 == 'Y';
    const std::string_view xt = h.y_major ? tokens[2] : tokens[0];
    const std::string_view yt = h.y_major ? tokens[0] : tokens[2];
    h.x_decreasing = xt[0] == '-';
    h.y_decreasing = yt[0] == '-';
    h.height = h.y_major ? n0 : n1;
    h.width = h.y_major ? n1 : n0;
    in.check_size(h.width, h.height, h.resolution_at, true);
    h.data = end + 1;
}

enum class Encoding { new_rle, flat, old_rle };

// The fewest bytes a scanline of `length` pixels can take: one flat pixel followed by chained
// old-style runs, each of which repeats up to 255 << (8 * k) pixels (Radiance oldreadcolrs).
std::uint64_t min_scanline_bytes(std::uint64_t length) {
    std::uint64_t bytes = 4, rest = length - 1;
    for (int k = 0; rest > 0; ++k) {
        bytes += 4;
        const std::uint64_t cover = k < 7 ? std::uint64_t{255} << (8 * k) : rest;
        rest -= std::min(rest, cover);
    }
    return bytes;
}

// Walks one scanline starting at `pos`, leaving `pos` after it. With `out` (4 * length bytes)
// it also stores the RGBE (or XYZE) bytes; without, it only checks. `index` names the scanline.
Encoding read_scanline(const Input& in, std::size_t& pos, std::uint64_t length, std::uint64_t index,
                       unsigned char* out) {
    const unsigned char* d = in.data();
    const std::size_t size = in.size();
    const std::string which = "scanline " + std::to_string(index);
    auto truncated = [&](std::uint64_t done) {
        in.fail_binary(size, "truncated " + which + ": the file ends after " + std::to_string(done) +
                                 " of its " + std::to_string(length) + " pixels");
    };
    if (length >= rgbe::min_rle_length && length <= rgbe::max_rle_length && size - pos >= 4 &&
        d[pos] == 2 && d[pos + 1] == 2 && !(d[pos + 2] & 0x80)) {
        // New-style: 2, 2, then the length big-endian; each channel run-length encoded apart.
        const std::uint64_t declared = std::uint64_t{d[pos + 2]} << 8 | d[pos + 3];
        if (declared != length) {
            in.fail_binary(pos, which + " says it has " + std::to_string(declared) +
                                    " pixels, but the resolution string says " + std::to_string(length));
        }
        pos += 4;
        for (int c = 0; c < 4; ++c) {
            std::uint64_t i = 0;
            while (i < length) {
                if (pos >= size) truncated(i);
                const std::size_t code_at = pos;
                const unsigned code = d[pos++];
                const bool run = code > 128;
                const std::uint64_t n = run ? code - 128 : code;
                if (i + n > length) {
                    in.fail_binary(code_at, std::string(run ? "a run" : "a literal") + " of " +
                                                std::to_string(n) + " at pixel " + std::to_string(i) +
                                                " runs past the end of " + which + " (" +
                                                std::to_string(length) + " pixels), channel " +
                                                std::to_string(c));
                }
                const std::uint64_t stored = run ? 1 : n;
                if (size - pos < stored) truncated(i);
                if (out) {
                    for (std::uint64_t k = 0; k < n; ++k) out[4 * (i + k) + c] = d[pos + (run ? 0 : k)];
                }
                pos += stored;
                i += n;
            }
        }
        return Encoding::new_rle;
    }
    // Flat pixels, where (1, 1, 1, n) repeats the previous pixel n << shift times, the shift
    // growing by 8 for each consecutive repeat (old-style RLE).
    bool any_run = false;
    int shift = 0;
    for (std::uint64_t i = 0; i < length;) {
        if (size - pos < 4) truncated(i);
        const unsigned char* p = d + pos;
        if (p[0] == 1 && p[1] == 1 && p[2] == 1) {
            if (i == 0) in.fail_binary(pos, which + " begins with a repeat, with no pixel before it");
            const std::uint64_t n = shift < 56 ? std::uint64_t{p[3]} << shift : length + 1;
            if (i + n > length) {
                in.fail_binary(pos, "a repeat of " + std::to_string(n) + " at pixel " + std::to_string(i) +
                                        " runs past the end of " + which + " (" +
                                        std::to_string(length) + " pixels)");
            }
            if (out)
                for (std::uint64_t k = 0; k < n; ++k)
                    for (int c = 0; c < 4; ++c) out[4 * (i + k) + c] = out[4 * (i - 1) + c];
            i += n;
            shift += 8;
            any_run = true;
        } else {
            if (out)
                for (int c = 0; c < 4; ++c) out[4 * i + c] = p[c];
            ++i;
            shift = 0;
        }
        pos += 4;
    }
    return any_run ? Encoding::old_rle : Encoding::flat;
}

std::string orientation_text(const Header& h) {
    std::string s = h.resolution;
    if (h.y_major && h.y_decreasing && !h.x_decreasing) return s + " (standard)";
    s += h.y_major ? " (rows" : " (columns";
    s += h.y_major ? (h.y_decreasing ? " top to bottom" : " bottom to top")
                   : (h.x_decreasing ? " right to left" : " left to right");
    s += h.y_major ? (h.x_decreasing ? ", each right to left)" : ", each left to right)")
                   : (h.y_decreasing ? ", each top to bottom)" : ", each bottom to top)");
    return s;
}

std::string number_text(double v) {
    char buf[32];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, end);
}

// CIE XYZ to linear Rec. 709 RGB (D65), the RGB of hdrtone images.
constexpr double xyz_to_rgb[3][3] = {{3.2404542, -1.5371385, -0.4985314},
                                     {-0.9692660, 1.8760108, 0.0415560},
                                     {0.0556434, -0.2040259, 1.0572252}};

}  // namespace

// Radiance writes "#?RADIANCE" first, but other programs put lines before it (a VIEW= line, a
// FORMAT= line first). The sniffer sees 64 bytes: it accepts a head whose lines, up to the
// first one that decides, are header-like (a comment "#...", or NAME=value with NAME made of
// letters, digits and '_'), and where the deciding line is "#?RADIANCE"/"#?RGBE" (the
// program-name line) or FORMAT=32-bit_rle_rgbe / 32-bit_rle_xyze. A line cut by the 64-byte
// limit decides only when its decisive text is complete. Anything else (a blank line, a
// control byte, a line of another shape before the decision) is not Radiance, so binary
// formats and the netpbm/PFM magic lines ("P3", "PF") are never taken for it.
bool sniff_rgbe(std::span<const unsigned char> head) {
    const std::string_view text(reinterpret_cast<const char*>(head.data()), head.size());
    std::size_t pos = 0;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        const bool complete = end != std::string_view::npos;
        if (!complete) end = text.size();
        std::string_view line = text.substr(pos, end - pos);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        for (char c : line)
            if (static_cast<unsigned char>(c) < 0x20 && c != '\t') return false;
        if (line.rfind("#?RADIANCE", 0) == 0 || line.rfind("#?RGBE", 0) == 0) return true;
        for (std::string_view f : {"FORMAT=32-bit_rle_rgbe", "FORMAT=32-bit_rle_xyze"})
            if (line.rfind(f, 0) == 0 && (complete || line.size() >= f.size())) return true;
        if (!complete) return false;  // undecided within the head
        if (line.empty()) return false;
        if (line.front() != '#') {
            const std::size_t eq = line.find('=');
            if (eq == 0 || eq == std::string_view::npos) return false;
            for (char c : line.substr(0, eq))
                if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
        }
        pos = end + 1;
    }
    return false;
}

bool needs_primaries(const Header& h, const ReadOptions& options) {
    return h.has_primaries && !h.xyze && !options.keep_primaries && !is_rec709(h.primaries, 1e-3);
}

void describe(const Header& h, const std::array<std::uint64_t, 3>& encodings, FileInfo& info) {
    info.format = "rgbe";
    auto& f = info.fields;
    f.emplace_back("FORMAT", h.format);
    f.emplace_back("EXPOSURE", h.has_exposure ? number_text(h.exposure) + " (divided out)"
                                              : std::string("absent (1)"));
    if (h.has_colorcorr) {
        f.emplace_back("COLORCORR", number_text(h.colorcorr[0]) + " " + number_text(h.colorcorr[1]) +
                                        " " + number_text(h.colorcorr[2]) + " (divided out)");
    }
    f.emplace_back("orientation", orientation_text(h));
    std::string enc;
    constexpr std::array<const char*, 3> names{"new-style RLE", "flat", "old-style RLE"};
    for (int k = 0; k < 3; ++k) {
        if (encodings[k] == 0) continue;
        if (!enc.empty()) enc += ", ";
        enc += std::string(names[k]) + " (" + std::to_string(encodings[k]) + " scanlines)";
    }
    f.emplace_back("scanline encoding", enc);
    for (const auto& kv : h.others) f.push_back(kv);
}

// One decoded scanline (RGBE or XYZE bytes) as linear Rec. 709 values, before primaries.
// What made values beyond the float range, for clamp_overflow's warning.
std::string overflow_cause(const Header& h) {
    return h.has_exposure    ? "divided by EXPOSURE=" + number_text(h.exposure)
           : h.has_colorcorr ? std::string("divided by COLORCORR=")
                             : std::string("after the colour conversion");
}

// RGB with nothing to divide out: (m + 0.5) 2^(e - 136) = (2m + 1) 2^(e - 137) has 9 significant
// bits and is at least 2^-136, so a float product gives it exactly (the double path's value),
// and it is below 2^128: no value can overflow.
bool plain_rgb(const Header& h) {
    return !h.xyze && h.exposure == 1.0 && h.colorcorr[0] == 1.0 && h.colorcorr[1] == 1.0 && h.colorcorr[2] == 1.0;
}
const std::array<float, 256> decode_factors_float = [] {
    std::array<float, 256> t{};
    for (int e = 0; e < 256; ++e) t[e] = static_cast<float>(rgbe::decode_factors[e]);  // exact
    return t;
}();

void decode_scanline(const Header& h, const unsigned char* buf, std::uint64_t length, float* dst) {
    if (plain_rgb(h)) {
        for (std::uint64_t i = 0; i < length; ++i) {
            const unsigned char* px = &buf[4 * i];
            const float f = decode_factors_float[px[3]];
            for (int c = 0; c < 3; ++c) dst[3 * i + c] = (static_cast<float>(px[c]) + 0.5f) * f;
        }
        return;
    }
    std::array<double, 3> scale;
    // At most 1e200 (a product of EXPOSURE values that underflowed to 0 would make 1 / 0, and
    // 0 * inf = NaN for black pixels): RGBE values below 2^127 times that stay finite in double,
    // and clamp_overflow catches what a float cannot hold.
    for (int c = 0; c < 3; ++c) scale[c] = std::min(1.0 / (h.exposure * h.colorcorr[c]), 1e200);
    for (std::uint64_t i = 0; i < length; ++i) {
        const unsigned char* px = &buf[4 * i];
        double v[3];
        for (int c = 0; c < 3; ++c) v[c] = rgbe::decode_channel(px[c], px[3]) * scale[c];
        if (h.xyze) {
            const double x = v[0], y = v[1], z = v[2];
            for (int c = 0; c < 3; ++c) v[c] = xyz_to_rgb[c][0] * x + xyz_to_rgb[c][1] * y + xyz_to_rgb[c][2] * z;
        }
        for (int c = 0; c < 3; ++c) dst[3 * i + c] = static_cast<float>(v[c]);
    }
}

LoadedImage read_rgbe(std::span<const unsigned char> bytes, const std::string& path,
                      const ReadOptions& options) {
    Input in(bytes, path, options);
    LoadedImage result;
    Header h;
    parse_variables(in, h, result.warnings);
    parse_resolution(in, h);

    const std::uint64_t length = h.y_major ? h.width : h.height;   // pixels per scanline
    const std::uint64_t count = h.y_major ? h.height : h.width;    // scanlines
    const std::uint64_t have = in.size() - std::min(h.data, in.size());
    const std::uint64_t min_bytes = min_scanline_bytes(length);
    if (count > have / min_bytes) {
        in.fail_binary(in.size(), "the file is too short for " + std::to_string(h.width) + "x" +
                                      std::to_string(h.height) + ": " + std::to_string(count) +
                                      " scanlines need at least " + std::to_string(min_bytes) +
                                      " bytes each, but only " + std::to_string(have) + " bytes follow");
    }

    // Check every scanline and remember where each starts.
    std::vector<std::size_t> starts(count + 1);
    std::array<std::uint64_t, 3> encodings{};
    std::size_t pos = h.data;
    for (std::uint64_t s = 0; s < count; ++s) {
        starts[s] = pos;
        ++encodings[static_cast<int>(read_scanline(in, pos, length, s, nullptr))];
    }
    starts[count] = pos;
    if (pos < in.size()) {
        result.warnings.push_back(quote_name(path) + ": " + std::to_string(in.size() - pos) +
                                  " bytes after the last scanline ignored");
    }

    result.image = Image(static_cast<int>(h.width), static_cast<int>(h.height), Image::Uninitialized{});
    Image& img = result.image;
    const int w = img.width(), ht = img.height();
    const bool standard = h.y_major && h.y_decreasing && !h.x_decreasing;  // scanline s is row s
    parallel_for_rows(static_cast<int>(count), static_cast<int>(length), [&](const RowChunk& chunk) {
        std::vector<unsigned char> buf(4 * length);
        std::vector<float> line(standard ? 0 : 3 * length);
        for (int s = chunk.y0; s < chunk.y1; ++s) {
            std::size_t p = starts[s];
            read_scanline(in, p, length, s, buf.data());
            decode_scanline(h, buf.data(), length, standard ? img.row(s).data() : line.data());
            if (standard) continue;
            for (std::uint64_t i = 0; i < length; ++i) {
                const int a = static_cast<int>(i);
                const int xi = h.y_major ? (h.x_decreasing ? w - 1 - a : a) : (h.x_decreasing ? w - 1 - s : s);
                const int yi = h.y_major ? (h.y_decreasing ? s : ht - 1 - s) : (h.y_decreasing ? a : ht - 1 - a);
                auto dst = img.at(xi, yi);
                for (int c = 0; c < 3; ++c) dst[c] = line[3 * i + c];
            }
        }
    });

    if (needs_primaries(h, options)) apply_matrix(img, *to_rec709(h.primaries));
    // RGBE values reach 2^127 and the largest float is ~2^128: a small EXPOSURE or COLORCORR, or
    // the colour matrices, can overflow it.
    clamp_overflow(result, path, overflow_cause(h));

    describe(h, encodings, result.info);
    return result;
}

namespace {

// Scanlines decoded one after the other from a window of the file that always holds the longest
// scanline possible (or the rest of the file), so every check of read_scanline applies as it
// does to the whole file, with errors at their file offsets. Standard orientation only.
class RgbeRowReader final : public RowReader {
public:
    RgbeRowReader(std::FILE* file, Header header, std::uint64_t file_size, const std::string& path,
                  const ReadOptions& options)
        : file_(file, &std::fclose), h_(std::move(header)), file_size_(file_size), path_(path), options_(options) {
        base_ = h_.data;
        // A new-style scanline stores at most 2 bytes per pixel and channel (literals of 1).
        window_ = 8 * h_.width + 64;
        if (needs_primaries(h_, options_)) matrix_ = *to_rec709(h_.primaries);
        describe(h_, encodings_, info_);
    }
    int width() const override { return static_cast<int>(h_.width); }
    int height() const override { return static_cast<int>(h_.height); }
    const FileInfo& info() const override { return info_; }
    const std::vector<std::string>& warnings() const override { return warnings_; }

    int read_rows(Image& band, int max_rows) override {
        const int w = width();
        const int rows = std::min<int>(max_rows, height() - next_);
        if (rows <= 0) return 0;
        if (band.width() != w || band.height() != rows) band = Image(w, rows, Image::Uninitialized{});
        if (codes_.size() < 4 * h_.width * static_cast<std::uint64_t>(rows)) codes_.resize(4 * h_.width * rows);
        // The band's scanlines are located and checked one after the other (a walk that stores
        // nothing and skips literals), then run-length decoded and converted in parallel.
        fill(static_cast<std::size_t>(rows) * window_);
        const Input in(std::span<const unsigned char>(buf_.data() + start_, buf_.size() - start_), path_, options_,
                       base_);
        starts_.resize(static_cast<std::size_t>(rows) + 1);
        std::size_t pos = 0;
        for (int r = 0; r < rows; ++r) {
            starts_[r] = pos;
            ++encodings_[static_cast<int>(read_scanline(in, pos, h_.width, next_ + r, nullptr))];
        }
        // Else after the matrix, which can overflow too; plain RGB cannot overflow.
        const bool clamp_here = !matrix_ && !plain_rgb(h_);
        overflowed_ += parallel_reduce_rows(rows, w, std::uint64_t{0}, [&](const RowChunk& c) {
            std::uint64_t overflowed = 0;
            for (int y = c.y0; y < c.y1; ++y) {
                std::size_t p = starts_[y];
                unsigned char* codes = codes_.data() + 4 * h_.width * y;
                read_scanline(in, p, h_.width, next_ + y, codes);
                decode_scanline(h_, codes, h_.width, band.row(y).data());
                if (clamp_here) overflowed += clamp_infinities(band.row(y));
            }
            return overflowed;
        }, [](std::uint64_t a, std::uint64_t b) { return a + b; });
        if (matrix_) {
            apply_matrix(band, *matrix_);
            overflowed_ += clamp_infinities(band.values());
        }
        start_ += pos;
        base_ += pos;
        next_ += rows;
        if (next_ == height()) finish();
        return rows;
    }

private:
    // Keeps at least `need` bytes from the current scanline in buf_ (fewer at the file's end).
    void fill(std::size_t need) {
        if (buf_.size() - start_ >= need || eof_) return;
        buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(start_));
        start_ = 0;
        while (buf_.size() < need && !eof_) {
            const std::size_t want = std::max<std::size_t>(need - buf_.size() + window_, 1 << 20);
            const std::size_t have = buf_.size();
            buf_.resize(have + want);
            const std::size_t got = std::fread(buf_.data() + have, 1, want, file_.get());
            buf_.resize(have + got);
            if (got < want) eof_ = true;
            if (std::ferror(file_.get())) throw Error(path_, "cannot read the file");
        }
    }
    void finish() {
        std::uint64_t rest = buf_.size() - start_;
        if (!eof_) rest = file_size_ - base_;
        if (rest > 0)
            warnings_.push_back(quote_name(path_) + ": " + std::to_string(rest) + " bytes after the last scanline ignored");
        if (overflowed_ > 0) warnings_.push_back(overflow_warning(path_, overflowed_, overflow_cause(h_)));
        info_ = {};
        describe(h_, encodings_, info_);
    }

    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
    Header h_;
    std::uint64_t file_size_;
    std::string path_;
    ReadOptions options_;
    std::optional<Matrix3> matrix_;
    // Grown without zero-filling: every byte is read into or decoded before it is used.
    std::vector<unsigned char, detail::DefaultInitAllocator<unsigned char>> buf_, codes_;
    std::vector<std::size_t> starts_;  // of the band's scanlines in buf_, from start_
    std::size_t start_ = 0, window_ = 0;
    std::uint64_t base_ = 0;  // file offset of buf_[start_]
    bool eof_ = false;
    int next_ = 0;
    std::uint64_t overflowed_ = 0;
    std::array<std::uint64_t, 3> encodings_{};
    FileInfo info_;
    std::vector<std::string> warnings_;
};

}  // namespace

std::unique_ptr<RowReader> rgbe_row_reader(const std::filesystem::path& path, const ReadOptions& options) {
    // The header within its first 64 KiB; anything else (a longer header, an error in it, a
    // file too short for its size, another orientation) is read whole by read_rgbe.
    std::optional<RowFile> f = open_row_file(path, 65536);
    if (!f) return nullptr;
    Header h;
    try {
        const std::string name = path.string();
        Input in(f->head, name, options);
        std::vector<std::string> warnings;
        parse_variables(in, h, warnings);
        if (!warnings.empty()) return nullptr;
        parse_resolution(in, h);
    } catch (const Error&) {
        return nullptr;
    }
    if (!(h.y_major && h.y_decreasing && !h.x_decreasing)) return nullptr;
    if (h.height > (f->size - std::min<std::uint64_t>(h.data, f->size)) / min_scanline_bytes(h.width)) return nullptr;
    if (::fseeko(f->file.get(), static_cast<off_t>(h.data), SEEK_SET) != 0) return nullptr;
    return std::make_unique<RgbeRowReader>(f->file.release(), std::move(h), f->size, path.string(), options);
}

}  // namespace hdrtone::io
