// SPDX-License-Identifier: MIT
// Mantiuk 2008, image statistics (paper section 5, eq. 9): the conditional density of band-pass
// contrast given the background luminance, over a stack of low-pass images made with an a-trous
// ("with holes") 5-tap kernel whose taps are 2^f pixels apart for band f, no decimation. Here on
// a whole image; mantiuk08_stats_rows.cpp computes the same counts from rows.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "hdrtone/color.hpp"
#include "hdrtone/parallel.hpp"
#include "core/plane.hpp"
#include "tmo/mantiuk08_atrous.hpp"
#include "tmo/mantiuk08_model.hpp"

namespace hdrtone::tmo::m08 {

namespace atrous {

namespace {

// The 5-tap binomial-like kernel (Burt & Adelson's with a = 0.4).
constexpr float kernel[5] = {0.05f, 0.25f, 0.4f, 0.25f, 0.05f};

// Round half up, or pfstmo's (int)(v + 0.5), which truncates towards zero below -0.5.
int round_bin(double v, bool pfstmo) {
    return pfstmo ? static_cast<int>(v + 0.5) : static_cast<int>(std::floor(v + 0.5));
}

}  // namespace

int mirror(int i, int n) {
    if (n == 1) return 0;
    const int period = 2 * (n - 1);
    i %= period;
    if (i < 0) i += period;
    return i < n ? i : period - i;
}

float smallest_positive(const float* rgb, int width, float m) {
    for (int x = 0; x < width; ++x) {
        const float l = luminance(rgb[3 * x], rgb[3 * x + 1], rgb[3 * x + 2]);
        if (l > 0 && l < m) m = l;
    }
    return m;
}

void log_luminance_row(const float* rgb, float* dst, int width, float floor_value) {
    for (int x = 0; x < width; ++x) {
        float l = luminance(rgb[3 * x], rgb[3 * x + 1], rgb[3 * x + 2]);
        if (!(l >= floor_value)) l = floor_value;  // also NaN
        l = std::min(l, static_cast<float>(luminance_ceiling));
        dst[x] = std::log10(l);
    }
}

void filter_row(const float* src, float* dst, int width, int step) {
    const int inner0 = 2 * step, inner1 = width - 2 * step;  // taps inside the row
    for (int x = 0; x < width; ++x) {
        float sum = 0;
        if (x >= inner0 && x < inner1) {
            for (int k = 0; k < 5; ++k) sum += src[x + (k - 2) * step] * kernel[k];
        } else {
            for (int k = 0; k < 5; ++k) sum += src[mirror(x + (k - 2) * step, width)] * kernel[k];
        }
        dst[x] = sum;
    }
}

void filter_column(const float* const rows[5], float* dst, int width) {
    for (int x = 0; x < width; ++x) {
        float sum = 0;
        for (int k = 0; k < 5; ++k) sum += rows[k][x] * kernel[k];
        dst[x] = sum;
    }
}

void count_row(const float* high, const float* low, int width, bool pfstmo_statistics,
               std::uint32_t* counts) {
    for (int x = 0; x < width; ++x) {
        const float background = low[x];
        const float g = high[x] - background;  // band-pass contrast, log10
        const int xi = round_bin((background - log_min) / node_step, pfstmo_statistics);
        if (xi < 0 || xi >= node_count) continue;
        int gi = round_bin((g + contrast_max) / node_step, pfstmo_statistics);
        if (gi < 0 || gi >= contrast_bins) continue;
        // Sub-bin but supra-threshold contrasts count as the smallest contrast.
        if (g > discrimination_threshold && g < node_step / 2) {
            gi = contrast_centre + 1;
        } else if (g < -discrimination_threshold && g > -node_step / 2) {
            gi = contrast_centre - 1;
        }
        ++counts[static_cast<std::size_t>(gi) * node_count + xi];
    }
}

std::vector<std::uint32_t> count_rows(int rows, int width,
                                      const std::function<void(int y, std::uint32_t* counts)>& count) {
    using Counts = std::vector<std::uint32_t>;
    const std::size_t size = static_cast<std::size_t>(contrast_bins) * node_count;
    return parallel_reduce_rows(rows, width, Counts(size, 0u), [&](const RowChunk& c) {
        Counts part(size, 0u);
        for (int y = c.y0; y < c.y1; ++y) count(y, part.data());
        return part;
    }, [](Counts a, const Counts& b) {
        for (std::size_t i = 0; i < a.size(); ++i) a[i] += b[i];
        return a;
    });
}

void finish_band(ConditionalDensity& density, int f) {
    for (int x = 0; x < node_count; ++x) {
        if (density.at(x, contrast_centre, f) == 0) continue;
        bool gradient_exists = false;
        for (int g = 0; g < contrast_bins; ++g)
            if (g != contrast_centre && density.at(x, g, f) != 0) gradient_exists = true;
        // A flat background with no contrast at all would leave its nodes unconstrained:
        // give it the smallest contrast in both directions. pfstmo does this everywhere.
        if (!gradient_exists || density.skip_top_contrast_bin) {
            density.at(x, contrast_centre + 1, f) += 1;
            density.at(x, contrast_centre - 1, f) += 1;
        }
        for (int g = 0; g < contrast_bins; ++g)
            if (g != contrast_centre) density.total += density.at(x, g, f);
    }
}

}  // namespace atrous

namespace {

// out = in filtered along rows then columns with the kernel at tap spacing `step`.
void atrous_filter(const Plane& in, Plane& temp, Plane& out,
                   int width, int height, int step) {
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y)
            atrous::filter_row(in.data() + static_cast<std::size_t>(y) * width,
                               temp.data() + static_cast<std::size_t>(y) * width, width, step);
    });
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const float* rows[5];
            for (int k = 0; k < 5; ++k)
                rows[k] = temp.data() +
                          static_cast<std::size_t>(atrous::mirror(y + (k - 2) * step, height)) * width;
            atrous::filter_column(rows, out.data() + static_cast<std::size_t>(y) * width, width);
        }
    });
}

}  // namespace

int band_count(double pixels_per_degree) {
    int f = 0;
    while (f < 8 && band_frequency(f, pixels_per_degree) > 3) ++f;
    return f + 1;
}

double band_frequency(int band, double pixels_per_degree) {
    return 0.5 * pixels_per_degree / static_cast<double>(1 << band);
}

ConditionalDensity empty_density(double pixels_per_degree, bool pfstmo_statistics) {
    ConditionalDensity density;
    density.bands = band_count(pixels_per_degree);
    density.pixels_per_degree = pixels_per_degree;
    density.skip_top_contrast_bin = pfstmo_statistics;
    density.counts.assign(static_cast<std::size_t>(density.bands) * contrast_bins * node_count,
                          0.0);
    return density;
}

ConditionalDensity conditional_density(const Image& image, double pixels_per_degree,
                                       bool pfstmo_statistics) {
    const int width = image.width(), height = image.height();
    const std::size_t pixels = image.pixel_count();
    ConditionalDensity density = empty_density(pixels_per_degree, pfstmo_statistics);
    if (pixels == 0) return density;

    // l = log10 Y, with Y below the smallest positive luminance (or 1e-8) raised to it.
    const float ceiling = static_cast<float>(luminance_ceiling);
    const float smallest = parallel_reduce_rows(height, width, ceiling, [&](const RowChunk& c) {
        float m = ceiling;
        for (int y = c.y0; y < c.y1; ++y) m = atrous::smallest_positive(image.row(y).data(), width, m);
        return m;
    }, [](float a, float b) { return std::min(a, b); });
    const float floor_value = std::max(smallest, static_cast<float>(luminance_floor));
    Plane high(pixels), low(pixels), temp(pixels);
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y)
            atrous::log_luminance_row(image.row(y).data(),
                                      high.data() + static_cast<std::size_t>(y) * width, width,
                                      floor_value);
    });

    // Per chunk and band: integer counts, combined in chunk order (exact, thread independent).
    for (int f = 0; f < density.bands; ++f) {
        atrous_filter(high, temp, low, width, height, 1 << f);
        const std::vector<std::uint32_t> counts_all = atrous::count_rows(height, width, [&](int y, std::uint32_t* counts) {
            const std::size_t o = static_cast<std::size_t>(y) * width;
            atrous::count_row(high.data() + o, low.data() + o, width, pfstmo_statistics, counts);
        });
        for (int g = 0; g < contrast_bins; ++g)
            for (int x = 0; x < node_count; ++x) density.at(x, g, f) += counts_all[g * node_count + x];
        atrous::finish_band(density, f);
        std::swap(high, low);  // the next band filters this low-pass image
    }
    return density;
}

}  // namespace hdrtone::tmo::m08
