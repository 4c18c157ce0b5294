// SPDX-License-Identifier: MIT
// Netpbm writer. HDR: the assignment's PPM, P3 (or P6) with a `#MAX=` comment holding the
// image's largest value and s = round(v * c / MAX) (assignment eq. 2). LDR: c = 255,
// s = round(clamp(v, 0, 1) * 255).

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "hdrtone/error.hpp"
#include "hdrtone/stats.hpp"
#include "io/decimal.hpp"
#include "io/encode.hpp"
#include "io/formats.hpp"

namespace hdrtone::io {

namespace {

constexpr std::uint64_t default_p3_resolution = std::uint64_t{1} << 30;
constexpr std::size_t max_line = 70;  // netpbm: plain lines should not exceed 70 characters

// Appends the samples of rows [y0, y1), each image row starting a new line, lines wrapped
// before 70 characters. Written through a raw pointer into room made for the worst case.
template <typename Code>
void format_plain_rows(const Image& image, int y0, int y1, ChunkText& text, Code code) {
    const std::size_t row_values = 3 * static_cast<std::size_t>(image.width());
    const std::size_t worst = (y1 - y0) * (row_values * 21 + 1);  // 20 digits and a separator each
    const std::size_t old_size = text.size();
    text.resize(old_size + worst);
    char* const base = text.data() + old_size;
    char* p = base;
    for (int y = y0; y < y1; ++y) {
        const std::span<const float> row = image.row(y);
        const char* line_start = p;
        if (!row.empty()) p = format_decimal(p, code(row[0]));
        for (std::size_t i = 1; i < row.size(); ++i) {
            const std::uint64_t s = code(row[i]);
            const int length = decimal_length(s);
            // A line break every ten or so samples, so no branch: it would be mispredicted.
            const bool wrap = static_cast<std::size_t>(p - line_start) + 1 + length > max_line;
            *p++ = wrap ? '\n' : ' ';
            line_start = wrap ? p : line_start;
            p = write_decimal(p, s, length);
        }
        *p++ = '\n';
    }
    text.resize(old_size + static_cast<std::size_t>(p - base));
}

template <typename Code>
void format_binary_rows(const Image& image, int y0, int y1, ChunkText& text, bool two_bytes,
                        Code code) {
    for (int y = y0; y < y1; ++y) {
        for (float v : image.row(y)) {
            auto s = static_cast<unsigned>(code(v));
            if (two_bytes) text.push_back(static_cast<char>(s >> 8));
            text.push_back(static_cast<char>(s & 0xff));
        }
    }
}

void write_text(ByteSink& out, const std::string& text) {
    out.write({reinterpret_cast<const unsigned char*>(text.data()), text.size()});
}

// The shortest decimal text that reads back to the same float.
std::string shortest(float v) {
    char buf[32];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, end);
}

}  // namespace

WriteReport write_netpbm(const Image& image, const WriteOptions& options, ByteSink& out) {
    const bool binary = options.netpbm.binary;
    const char* magic = binary ? "P6\n" : "P3\n";
    const std::string size = std::to_string(image.width()) + " " + std::to_string(image.height()) + "\n";

    if (options.range == Range::ldr) {
        WriteReport report = ldr_report(image, "PPM");
        write_text(out, magic + size + "255\n");
        auto code = [](float v) { return quantise(v, 255); };
        write_rows(image, out, [&](int y0, int y1, ChunkText& t) {
            if (binary) {
                format_binary_rows(image, y0, y1, t, false, code);
            } else {
                format_plain_rows(image, y0, y1, t, code);
            }
        });
        return report;
    }

    std::uint64_t c = options.netpbm.resolution;
    if (c == 0) c = binary ? 65535 : default_p3_resolution;
    if (c > std::uint64_t(std::numeric_limits<std::int64_t>::max()))
        throw UsageError("PPM colour resolution must be at most 2^63 - 1");
    if (binary && c > 65535)
        throw UsageError("binary PPM (P6) colour resolution must be at most 65535, got " + std::to_string(c));

    // MAX is the largest finite value, as a float written to read back exactly.
    float m = max_value(image);
    WriteReport report;
    if (!(m > 0.0f)) m = 1.0f;
    const double to_code = static_cast<double>(c) / static_cast<double>(m);
    const double c_double = static_cast<double>(c);
    const std::uint64_t clipped =
        count_values(image, [](float v) { return !(v >= 0.0f) || !std::isfinite(v); });
    if (clipped > 0) {
        report.clipped = clipped;
        report.warnings.push_back(std::to_string(clipped) +
                                  " negative or non-finite values were written as 0 (or MAX for +inf)");
    }
    auto code = [&](float v) -> std::uint64_t {
        if (!(v > 0.0f)) return 0;
        double x = static_cast<double>(v) * to_code;
        if (!(x < c_double)) return c;
        // x < c <= 2^63 - 1, so x + 0.5 < 2^63: the signed conversion, one instruction where the
        // unsigned one is a branchy sequence on x86-64, gives the same integer.
        return static_cast<std::uint64_t>(static_cast<std::int64_t>(x + 0.5));
    };
    write_text(out, magic + std::string("#MAX=") + shortest(m) + "\n" + size + std::to_string(c) + "\n");
    write_rows(image, out, [&](int y0, int y1, ChunkText& t) {
        if (binary) {
            format_binary_rows(image, y0, y1, t, c > 255, code);
        } else {
            format_plain_rows(image, y0, y1, t, code);
        }
    });
    return report;
}

}  // namespace hdrtone::io
