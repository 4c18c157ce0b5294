// SPDX-License-Identifier: MIT
// TMQI (Yeganeh & Wang, IEEE TIP 2013): luminance, scales, naturalness and the final score.
// The structural fidelity of one scale is in tmqi_structure.cpp.

#include "hdrtone/tmqi.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

#include "hdrtone/parallel.hpp"
#include "quality/tmqi_internal.hpp"

namespace hdrtone {

namespace tmqi_detail {

namespace {

// Eq. 7-8: brightness is Gaussian, contrast Beta-distributed (parameters fitted in the paper).
constexpr double brightness_mean = 115.94, brightness_sd = 27.99;
constexpr double contrast_scale = 64.29, beta_a = 4.4, beta_b = 10.1;
constexpr double q_a = 0.8012, q_alpha = 0.3046, q_beta = 0.7088;  // eq. 10

}  // namespace

HdrScale hdr_scale(const Image& hdr) {
    const int chunks = row_chunk_count(hdr.height(), hdr.width());
    struct Range {
        double min = std::numeric_limits<double>::infinity();
        double max = -std::numeric_limits<double>::infinity();
        long bad = -1;  // first pixel with a non-finite value in this chunk
    };
    std::vector<Range> ranges(static_cast<std::size_t>(chunks));
    parallel_for_rows(hdr.height(), hdr.width(), [&](const RowChunk& chunk) {
        Range r;
        for (int row = chunk.y0; row < chunk.y1; ++row) {
            const auto v = hdr.row(row);
            for (int x = 0; x < hdr.width(); ++x) {
                if (!std::isfinite(v[3 * x]) || !std::isfinite(v[3 * x + 1]) ||
                    !std::isfinite(v[3 * x + 2])) {
                    if (r.bad < 0) r.bad = static_cast<long>(row) * hdr.width() + x;
                    continue;
                }
                const double lum =
                    weight_r * v[3 * x] + weight_g * v[3 * x + 1] + weight_b * v[3 * x + 2];
                r.min = std::min(r.min, lum);
                r.max = std::max(r.max, lum);
            }
        }
        ranges[static_cast<std::size_t>(chunk.index)] = r;
    });
    Range all;
    for (const Range& r : ranges) {
        if (r.bad >= 0) {
            throw std::invalid_argument("tmqi: the HDR image has a non-finite value at pixel (" +
                                        std::to_string(r.bad % hdr.width()) + ", " +
                                        std::to_string(r.bad / hdr.width()) + ")");
        }
        all.min = std::min(all.min, r.min);
        all.max = std::max(all.max, r.max);
    }
    // Step 1: Y <- round((2^32 - 1) / (max - min)) (Y - min); a constant image becomes 0.
    // The factor is finite: float inputs give max - min >= 0.0722 * 2^-149 when it is not 0.
    return {all.min, all.max > all.min ? std::round(4294967295.0 / (all.max - all.min)) : 0.0};
}

Source::Source(const Image& hdr, std::span<const std::uint8_t> codes)
    : hdr_(hdr), scale_(hdr_scale(hdr)), codes_(codes.data()) {}

Source::Source(const Image& hdr, const Image& ldr)
    : hdr_(hdr), scale_(hdr_scale(hdr)), ldr_(&ldr) {}

void Source::hdr_row(int y, double* out) const {
    const auto v = hdr_.row(y);
    for (int x = 0; x < hdr_.width(); ++x) {
        const double lum = weight_r * v[3 * x] + weight_g * v[3 * x + 1] + weight_b * v[3 * x + 2];
        out[x] = scale_.factor * (lum - scale_.min);
    }
}

void Source::ldr_row(int y, double* out) const {
    const int width = hdr_.width();
    if (codes_) {
        const std::uint8_t* c = codes_ + 3 * static_cast<std::size_t>(y) * width;
        for (int x = 0; x < width; ++x)
            out[x] = weight_r * c[3 * x] + weight_g * c[3 * x + 1] + weight_b * c[3 * x + 2];
        return;
    }
    // The code values k of k/255 (checked by the caller), as ldr_code_values reads them.
    const auto v = ldr_->row(y);
    auto code = [](float value) { return nearest_integer(value * 255.0); };
    for (int x = 0; x < width; ++x)
        out[x] = weight_r * code(v[3 * x]) + weight_g * code(v[3 * x + 1]) +
                 weight_b * code(v[3 * x + 2]);
}

Luma hdr_luminance(const Image& hdr) {
    const std::vector<std::uint8_t> none(3 * hdr.pixel_count());
    const Source source(hdr, none);
    Luma y{hdr.width(), hdr.height(), std::vector<double>(hdr.pixel_count())};
    for (int row = 0; row < hdr.height(); ++row)
        source.hdr_row(row, y.values.data() + static_cast<std::size_t>(row) * y.width);
    return y;
}

Luma ldr_luminance(std::span<const std::uint8_t> rgb, int width, int height) {
    Luma y{width, height, std::vector<double>(static_cast<std::size_t>(width) * height)};
    for (std::size_t i = 0; i < y.values.size(); ++i)
        y.values[i] = weight_r * rgb[3 * i] + weight_g * rgb[3 * i + 1] + weight_b * rgb[3 * i + 2];
    return y;
}

Luma reduce_half(const Luma& in) {
    Luma out{(in.width + 1) / 2, (in.height + 1) / 2, {}};
    out.values.resize(static_cast<std::size_t>(out.width) * out.height);
    const std::size_t w = static_cast<std::size_t>(in.width);
    parallel_for_rows(out.height, out.width, [&](const RowChunk& chunk) {
        for (int y = chunk.y0; y < chunk.y1; ++y) {
            // Symmetric padding: a missing row or column is the last one repeated.
            const double* r0 = in.values.data() + static_cast<std::size_t>(2 * y) * w;
            const double* r1 =
                in.values.data() + static_cast<std::size_t>(std::min(2 * y + 1, in.height - 1)) * w;
            double* o = out.values.data() + static_cast<std::size_t>(y) * out.width;
            for (int x = 0; x < out.width; ++x) {
                const int x0 = 2 * x, x1 = std::min(2 * x + 1, in.width - 1);
                o[x] = ((r0[x0] + r0[x1]) + (r1[x0] + r1[x1])) * 0.25;
            }
        }
    });
    return out;
}

void Source::rows(int level, int y, double* h, double* l, std::vector<double>& scratch) const {
    if (level == 0) {
        hdr_row(y, h);
        ldr_row(y, l);
        return;
    }
    // Level 1: the 2x2 mean of rows 2y and 2y + 1 (the last row repeated when missing).
    const int width = hdr_.width(), y1 = std::min(2 * y + 1, hdr_.height() - 1);
    const std::size_t w = static_cast<std::size_t>(width);
    scratch.resize(4 * w);
    hdr_row(2 * y, scratch.data());
    hdr_row(y1, scratch.data() + w);
    ldr_row(2 * y, scratch.data() + 2 * w);
    ldr_row(y1, scratch.data() + 3 * w);
    for (int plane = 0; plane < 2; ++plane) {
        const double* r0 = scratch.data() + 2 * plane * w;
        const double* r1 = r0 + w;
        double* o = plane == 0 ? h : l;
        for (int x = 0; x < (width + 1) / 2; ++x) {
            const int x0 = 2 * x, x1 = std::min(2 * x + 1, width - 1);
            o[x] = ((r0[x0] + r0[x1]) + (r1[x0] + r1[x1])) * 0.25;
        }
    }
}

std::pair<Luma, Luma> reduce_level1(const Source& source) {
    const int width = source.width(1), height = source.height(1);
    Luma h{(width + 1) / 2, (height + 1) / 2, {}};
    h.values.resize(static_cast<std::size_t>(h.width) * h.height);
    Luma l = h;
    const std::size_t w = static_cast<std::size_t>(width);
    parallel_for_rows(h.height, h.width, [&](const RowChunk& chunk) {
        std::vector<double> rows(4 * w), scratch;  // level-1 HDR rows 2y, 2y + 1, then LDR rows
        for (int y = chunk.y0; y < chunk.y1; ++y) {
            const int y1 = std::min(2 * y + 1, height - 1);
            source.rows(1, 2 * y, rows.data(), rows.data() + 2 * w, scratch);
            source.rows(1, y1, rows.data() + w, rows.data() + 3 * w, scratch);
            for (int plane = 0; plane < 2; ++plane) {
                const double* r0 = rows.data() + 2 * plane * w;
                const double* r1 = r0 + w;
                double* o =
                    (plane == 0 ? h : l).values.data() + static_cast<std::size_t>(y) * h.width;
                for (int x = 0; x < h.width; ++x) {
                    const int x0 = 2 * x, x1 = std::min(2 * x + 1, width - 1);
                    o[x] = ((r0[x0] + r0[x1]) + (r1[x0] + r1[x1])) * 0.25;
                }
            }
        }
    });
    return {std::move(h), std::move(l)};
}

const std::array<double, window>& gaussian_taps() {
    static const std::array<double, window> taps = [] {
        std::array<double, window> t{};
        double sum = 0;
        for (int k = 0; k < window; ++k) {
            const double d = k - radius;
            t[k] = std::exp(-d * d / (2 * 1.5 * 1.5));
            sum += t[k];
        }
        for (double& v : t) v /= sum;
        return t;
    }();
    return taps;
}

double csf(double f) {
    return 100 * 2.6 * (0.0192 + 0.114 * f) * std::exp(-std::pow(0.114 * f, 1.1));
}

double visibility_threshold(double f) { return 128 / (1.4 * csf(f)); }

// rows(y0, count, buffer) gives a pointer to LDR rows y0 .. y0 + count - 1 (stride width).
template <typename Rows>
Naturalness naturalness_of(int width, int height, const Rows& rows) {
    const int bw = (width + window - 1) / window, bh = (height + window - 1) / window;
    const std::size_t w = static_cast<std::size_t>(width);
    // Per row of blocks: the sum of the luminance and the sum of block deviations weighted by the
    // real pixels each block covers; combined in order below.
    std::vector<double> sums(static_cast<std::size_t>(bh)), weighted(static_cast<std::size_t>(bh));
    parallel_for(bh, [&](int by) {
        const int y0 = by * window, y1 = std::min(height, y0 + window);
        std::vector<double> buffer;
        const double* values = rows(y0, y1 - y0, buffer);
        double row_sum = 0, row_weighted = 0;
        for (int bx = 0; bx < bw; ++bx) {
            const int x0 = bx * window, x1 = std::min(width, x0 + window);
            double s = 0;
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) s += values[(y - y0) * w + x];
            const double mean = s / (window * window);
            const int real = (y1 - y0) * (x1 - x0);
            // The zero padding counts as (window^2 - real) values of 0.
            double ss = (window * window - real) * mean * mean;
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    const double d = values[(y - y0) * w + x] - mean;
                    ss += d * d;
                }
            row_sum += s;
            row_weighted += real * std::sqrt(ss / (window * window - 1));
        }
        sums[static_cast<std::size_t>(by)] = row_sum;
        weighted[static_cast<std::size_t>(by)] = row_weighted;
    });
    double total = 0, total_weighted = 0;
    for (int by = 0; by < bh; ++by) {
        total += sums[static_cast<std::size_t>(by)];
        total_weighted += weighted[static_cast<std::size_t>(by)];
    }
    const double pixels = static_cast<double>(width) * height;
    Naturalness n;
    n.mean = total / pixels;
    n.contrast = total_weighted / pixels;
    const double dm = n.mean - brightness_mean;
    n.p_m = std::exp(-dm * dm / (2 * brightness_sd * brightness_sd));
    // Beta density over its value at the mode: the Beta function cancels.
    const double mode = (beta_a - 1) / (beta_a + beta_b - 2);
    const double x = n.contrast / contrast_scale;
    n.p_c = x > 0 && x < 1
                ? std::pow(x / mode, beta_a - 1) * std::pow((1 - x) / (1 - mode), beta_b - 1)
                : 0.0;
    n.n = n.p_m * n.p_c;
    return n;
}

Naturalness naturalness(const Luma& l) {
    return naturalness_of(l.width, l.height, [&](int y0, int, std::vector<double>&) {
        return l.values.data() + static_cast<std::size_t>(y0) * l.width;
    });
}

Naturalness naturalness(const Source& source) {
    const std::size_t w = static_cast<std::size_t>(source.width());
    return naturalness_of(source.width(), source.height(),
                          [&](int y0, int count, std::vector<double>& buffer) {
                              buffer.resize(count * w);
                              for (int r = 0; r < count; ++r)
                                  source.ldr_row(y0 + r, buffer.data() + r * w);
                              return static_cast<const double*>(buffer.data());
                          });
}

double combine(double s, double n) {
    return q_a * std::pow(s, q_alpha) + (1 - q_a) * std::pow(n, q_beta);
}

}  // namespace tmqi_detail

namespace {

using namespace tmqi_detail;

void check_sizes(int width, int height) {
    if (width < window || height < window) {
        throw std::invalid_argument("tmqi: the images are " + std::to_string(width) + "x" +
                                    std::to_string(height) + ", smaller than the 11x11 window");
    }
}

// Replicates the valid region's map (out_width x out_height) into a width x height plane.
void expand_map(const std::vector<float>& valid, int width, int height, std::vector<float>& map) {
    const int out_width = width - (window - 1), out_height = height - (window - 1);
    map.resize(static_cast<std::size_t>(width) * height);
    for (int y = 0; y < height; ++y) {
        const int vy = std::clamp(y - radius, 0, out_height - 1);
        for (int x = 0; x < width; ++x) {
            const int vx = std::clamp(x - radius, 0, out_width - 1);
            map[static_cast<std::size_t>(y) * width + x] =
                valid[static_cast<std::size_t>(vy) * out_width + vx];
        }
    }
}

TmqiResult score(const Source& source, std::vector<float>* s_map) {
    TmqiResult result;
    result.n = naturalness(source).n;
    double log_s = 0, weight_sum = 0;
    // Scales 0 and 1 are streamed from the images; from scale 2 on (1/16 of the pixels) planes.
    Luma h, l;
    for (int scale = 0; scale < 5; ++scale) {
        if (scale == 2) {
            std::tie(h, l) = reduce_level1(source);
        } else if (scale > 2) {
            h = reduce_half(h);
            l = reduce_half(l);
        }
        const int width = scale < 2 ? source.width(scale) : h.width;
        const int height = scale < 2 ? source.height(scale) : h.height;
        if (width < window || height < window) {
            result.s_scales[scale] = std::numeric_limits<double>::quiet_NaN();
            continue;
        }
        double sf = 0;
        if (scale < 2) {
            std::vector<float> valid;
            const bool want_map = scale == 0 && s_map;
            sf =
                structural_fidelity(source, scale, frequencies[scale], want_map ? &valid : nullptr);
            if (want_map) expand_map(valid, width, height, *s_map);
        } else {
            sf = structural_fidelity(h, l, frequencies[scale], nullptr);
        }
        result.s_scales[scale] = sf;
        ++result.scale_count;
        weight_sum += scale_weights[scale];
        log_s +=
            sf > 0 ? scale_weights[scale] * std::log(sf) : -std::numeric_limits<double>::infinity();
    }
    // All five scales: prod S_f^w exactly (the paper's weights sum to 1.0001, not 1). With scales
    // left out, the remaining weights are renormalised to sum 1.
    result.s = std::exp(result.scale_count == 5 ? log_s : log_s / weight_sum);
    result.q = combine(result.s, result.n);
    return result;
}

// Whether v * 255 is within 1e-3 of an integer k in [0, 255] (false for NaN).
bool is_code_value(float value) {
    const double v = static_cast<double>(value) * 255.0;
    const double k = nearest_integer(v);
    return std::abs(v - k) <= 1e-3 && k >= 0 && k <= 255;
}

// The code value k of an LDR value v = k / 255 (within 1e-3 of a code step), else throws.
std::uint8_t code_value(const Image& ldr, std::size_t index) {
    const float value = ldr.values()[index];
    const double k = nearest_integer(static_cast<double>(value) * 255.0);
    if (!is_code_value(value)) {
        const std::size_t pixel = index / 3, width = static_cast<std::size_t>(ldr.width());
        throw std::invalid_argument(
            "tmqi: the LDR image is not 8-bit: value " + std::to_string(value) + " at pixel (" +
            std::to_string(pixel % width) + ", " + std::to_string(pixel / width) + "), channel " +
            std::to_string(index % 3) + " is not k/255 for an integer k in [0, 255]");
    }
    return static_cast<std::uint8_t>(k);
}

// Throws unless every LDR value is a code value; the message names the first that is not.
void check_code_values(const Image& ldr) {
    std::vector<char> bad(static_cast<std::size_t>(row_chunk_count(ldr.height(), ldr.width())), 0);
    parallel_for_rows(ldr.height(), ldr.width(), [&](const RowChunk& chunk) {
        bool ok = true;
        for (int y = chunk.y0; y < chunk.y1; ++y)
            for (float v : ldr.row(y)) ok &= is_code_value(v);  // no early exit: vectorises
        bad[static_cast<std::size_t>(chunk.index)] = !ok;
    });
    if (std::find(bad.begin(), bad.end(), 1) == bad.end()) return;
    for (std::size_t i = 0; i < ldr.value_count(); ++i) code_value(ldr, i);  // throws at the first
}

}  // namespace

TmqiResult tmqi(const Image& hdr, std::span<const std::uint8_t> ldr_rgb,
                std::vector<float>* s_map) {
    check_sizes(hdr.width(), hdr.height());
    if (ldr_rgb.size() != 3 * hdr.pixel_count()) {
        throw std::invalid_argument("tmqi: the LDR image has " + std::to_string(ldr_rgb.size()) +
                                    " values, the HDR image " + std::to_string(hdr.width()) + "x" +
                                    std::to_string(hdr.height()) + " needs " +
                                    std::to_string(3 * hdr.pixel_count()));
    }
    return score(Source(hdr, ldr_rgb), s_map);
}

TmqiResult tmqi(const Image& hdr, const Image& ldr, std::vector<float>* s_map) {
    if (hdr.width() != ldr.width() || hdr.height() != ldr.height()) {
        throw std::invalid_argument("tmqi: the HDR image is " + std::to_string(hdr.width()) + "x" +
                                    std::to_string(hdr.height()) + " but the LDR image is " +
                                    std::to_string(ldr.width()) + "x" +
                                    std::to_string(ldr.height()));
    }
    check_sizes(hdr.width(), hdr.height());
    check_code_values(ldr);  // Source reads the codes again, row by row
    return score(Source(hdr, ldr), s_map);
}

std::vector<std::uint8_t> ldr_code_values(const Image& ldr) {
    std::vector<std::uint8_t> codes(ldr.value_count());
    for (std::size_t i = 0; i < codes.size(); ++i) codes[i] = code_value(ldr, i);
    return codes;
}

std::vector<std::uint8_t> quantise_8bit(const Image& encoded) {
    const auto values = encoded.values();
    std::vector<std::uint8_t> codes(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
        const float v = values[i] > 0.0f ? std::min(values[i], 1.0f) : 0.0f;  // NaN -> 0
        codes[i] = static_cast<std::uint8_t>(std::lround(v * 255.0f));
    }
    return codes;
}

}  // namespace hdrtone
