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
#include "io/row_io.hpp"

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

// The rows of a P3 or P6 file; the HDR header's MAX comes from the setup (the largest finite
// value of the whole image, known before the first row).
class NetpbmRowWriter final : public RowWriter {
public:
    explicit NetpbmRowWriter(const RowWriterSetup& setup) : options_(*setup.options), out_(*setup.out) {
        const bool binary = options_.netpbm.binary;
        const char* magic = binary ? "P6\n" : "P3\n";
        const std::string size = std::to_string(setup.width) + " " + std::to_string(setup.height) + "\n";
        values_ = 3 * static_cast<std::uint64_t>(setup.width) * static_cast<std::uint64_t>(setup.height);
        if (options_.range == Range::ldr) {
            write_text(out_, magic + size + "255\n");
            return;
        }
        c_ = options_.netpbm.resolution;
        if (c_ == 0) c_ = binary ? 65535 : default_p3_resolution;
        if (c_ > std::uint64_t(std::numeric_limits<std::int64_t>::max()))
            throw UsageError("PPM colour resolution must be at most 2^63 - 1");
        if (binary && c_ > 65535)
            throw UsageError("binary PPM (P6) colour resolution must be at most 65535, got " + std::to_string(c_));
        // MAX is the largest finite value, as a float written to read back exactly.
        float m = static_cast<float>(setup.max_value);
        if (!(m > 0.0f)) m = 1.0f;
        to_code_ = static_cast<double>(c_) / static_cast<double>(m);
        write_text(out_, magic + std::string("#MAX=") + shortest(m) + "\n" + size + std::to_string(c_) + "\n");
    }

    void write_rows(const Image& image) override {
        const bool binary = options_.netpbm.binary;
        if (options_.range == Range::ldr) {
            clipped_ += count_out_of_unit_range(image);
            auto code = [](float v) { return quantise(v, 255); };
            io::write_rows(image, out_, [&](int y0, int y1, ChunkText& t) {
                if (binary) {
                    format_binary_rows(image, y0, y1, t, false, code);
                } else {
                    format_plain_rows(image, y0, y1, t, code);
                }
            });
            return;
        }
        clipped_ += count_values(image, [](float v) { return !(v >= 0.0f) || !std::isfinite(v); });
        const double to_code = to_code_;
        const std::uint64_t c = c_;
        const double c_double = static_cast<double>(c);
        auto code = [&](float v) -> std::uint64_t {
            if (!(v > 0.0f)) return 0;
            double x = static_cast<double>(v) * to_code;
            if (!(x < c_double)) return c;
            // x < c <= 2^63 - 1, so x + 0.5 < 2^63: the signed conversion, one instruction where
            // the unsigned one is a branchy sequence on x86-64, gives the same integer.
            return static_cast<std::uint64_t>(static_cast<std::int64_t>(x + 0.5));
        };
        io::write_rows(image, out_, [&](int y0, int y1, ChunkText& t) {
            if (binary) {
                format_binary_rows(image, y0, y1, t, c > 255, code);
            } else {
                format_plain_rows(image, y0, y1, t, code);
            }
        });
    }

    WriteReport finish() override {
        WriteReport report;
        if (clipped_ == 0) return report;
        report.clipped = clipped_;
        if (options_.range == Range::ldr) {
            report.warnings.push_back(std::to_string(clipped_) + " of " + std::to_string(values_) +
                                      " values were outside [0, 1] and were clipped for the LDR PPM output");
        } else {
            report.warnings.push_back(std::to_string(clipped_) +
                                      " negative or non-finite values were written as 0 (or MAX for +inf)");
        }
        return report;
    }

private:
    const WriteOptions& options_;
    ByteSink& out_;
    std::uint64_t c_ = 0;
    double to_code_ = 0;
    std::uint64_t values_ = 0;
    std::uint64_t clipped_ = 0;
};

}  // namespace

bool netpbm_needs_max(const WriteOptions& options) { return options.range == Range::hdr; }

std::unique_ptr<RowWriter> netpbm_row_writer(const RowWriterSetup& setup) {
    return std::make_unique<NetpbmRowWriter>(setup);
}

WriteReport write_netpbm(const Image& image, const WriteOptions& options, ByteSink& out) {
    const RowWriterSetup setup{.width = image.width(), .height = image.height(), .options = &options, .out = &out,
                               .max_value = options.range == Range::hdr ? max_value(image) : 0.0};
    NetpbmRowWriter writer(setup);
    return write_through_rows(image, writer);
}

}  // namespace hdrtone::io
