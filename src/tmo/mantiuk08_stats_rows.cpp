// SPDX-License-Identifier: MIT
// Mantiuk 2008, image statistics from rows (DensityRows, mantiuk08_model.hpp): the a-trous stack
// of conditional_density as a pipeline of levels, each holding a window of its input rows, so a
// streamed image is never whole in memory. Integer counts: the same bits as the whole image.

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "hdrtone/parallel.hpp"
#include "tmo/mantiuk08_atrous.hpp"
#include "tmo/mantiuk08_model.hpp"

namespace hdrtone::tmo::m08 {

namespace {

constexpr std::size_t band_size = static_cast<std::size_t>(contrast_bins) * node_count;
// Pixels per block of rows taken through the levels at once: enough rows for parallel chunks,
// few enough that the blocks stay small beside the windows.
constexpr int block_pixels = 1 << 16;

}  // namespace

// Level f filters band f's image (its input, arriving row by row) at tap spacing step = 2^f
// into band f + 1's, and counts band f. Rings of rows indexed by y % capacity: `raw`, the input
// rows not yet counted (at most 2 step + block), and `filtered`, the same rows filtered along
// the row, from 2 step above the next output row (at most 4 step + block). A ring as tall as
// the image holds it whole.
struct DensityRows::Level {
    int step = 1;
    int raw_rows = 0, filtered_rows = 0;
    Plane raw, filtered, out;  // out: a block of output rows, band f + 1's input
    int arrived = 0;           // input rows received
    int done = 0;              // output rows made and counted
    std::vector<std::uint64_t> counts;
};

DensityRows::DensityRows(int width, int height, double pixels_per_degree, bool pfstmo_statistics)
    : width_(std::max(width, 0)),
      height_(std::max(height, 0)),
      block_(std::clamp(block_pixels / std::max(width_, 1), 1, std::max(height_, 1))),
      density_(empty_density(pixels_per_degree, pfstmo_statistics)),
      smallest_(static_cast<float>(luminance_ceiling)) {}

DensityRows::~DensityRows() = default;
DensityRows::DensityRows(DensityRows&&) noexcept = default;
DensityRows& DensityRows::operator=(DensityRows&&) noexcept = default;

void DensityRows::add_floor_rows(const Image& band) {
    if (band.width() != width_ || floor_rows_ + band.height() > height_)
        throw std::logic_error("DensityRows: more rows than the image has");
    const int w = width_;
    smallest_ = parallel_reduce_rows(band.height(), w, smallest_, [&](const RowChunk& c) {
        float m = static_cast<float>(luminance_ceiling);
        for (int y = c.y0; y < c.y1; ++y) m = atrous::smallest_positive(band.row(y).data(), w, m);
        return m;
    }, [](float a, float b) { return std::min(a, b); });
    floor_rows_ += band.height();
}

std::uint64_t DensityRows::work_bytes() const {
    std::uint64_t rows = static_cast<std::uint64_t>(block_);  // input_
    for (int f = 0; f < density_.bands; ++f) {
        const std::uint64_t step = std::uint64_t{1} << f;
        rows += std::min<std::uint64_t>(height_, 2 * step + block_) +
                std::min<std::uint64_t>(height_, 4 * step + block_) + block_;
    }
    return rows * static_cast<std::uint64_t>(width_) * sizeof(float) +
           static_cast<std::uint64_t>(density_.bands) * band_size * sizeof(std::uint64_t);
}

void DensityRows::start() {
    const std::size_t w = static_cast<std::size_t>(width_);
    input_.resize(static_cast<std::size_t>(block_) * w);
    levels_.resize(static_cast<std::size_t>(density_.bands));
    for (int f = 0; f < density_.bands; ++f) {
        Level& l = levels_[static_cast<std::size_t>(f)];
        l.step = 1 << f;
        l.raw_rows = static_cast<int>(std::min<long>(height_, 2L * l.step + block_));
        l.filtered_rows = static_cast<int>(std::min<long>(height_, 4L * l.step + block_));
        l.raw.resize(static_cast<std::size_t>(l.raw_rows) * w);
        l.filtered.resize(static_cast<std::size_t>(l.filtered_rows) * w);
        l.out.resize(static_cast<std::size_t>(block_) * w);
        l.counts.assign(band_size, 0);
    }
}

void DensityRows::add_rows(const Image& band) {
    if (floor_rows_ != height_) throw std::logic_error("DensityRows: add_rows before every add_floor_rows");
    if (band.width() != width_ || rows_ + band.height() > height_)
        throw std::logic_error("DensityRows: more rows than the image has");
    if (levels_.empty()) start();
    const float floor_value = std::max(smallest_, static_cast<float>(luminance_floor));
    const int w = width_;
    for (int y0 = 0; y0 < band.height(); y0 += block_) {
        const int n = std::min(block_, band.height() - y0);
        parallel_for_rows(n, w, [&](const RowChunk& c) {
            for (int y = c.y0; y < c.y1; ++y)
                atrous::log_luminance_row(band.row(y0 + y).data(),
                                          input_.data() + static_cast<std::size_t>(y) * w, w, floor_value);
        });
        push(0, input_.data(), n);
    }
    rows_ += band.height();
}

// `count` rows of level f's input (from row levels_[f].arrived on), then every output row they
// complete: made, counted, and handed to the next level.
void DensityRows::push(int f, const float* rows, int count) {
    Level& l = levels_[static_cast<std::size_t>(f)];
    const std::size_t w = static_cast<std::size_t>(width_);
    const int y_in = l.arrived;
    parallel_for_rows(count, width_, [&](const RowChunk& c) {
        for (int r = c.y0; r < c.y1; ++r) {
            const float* src = rows + static_cast<std::size_t>(r) * w;
            const int y = y_in + r;
            std::memcpy(l.raw.data() + static_cast<std::size_t>(y % l.raw_rows) * w, src, w * sizeof(float));
            atrous::filter_row(src, l.filtered.data() + static_cast<std::size_t>(y % l.filtered_rows) * w, width_,
                               l.step);
        }
    });
    l.arrived += count;
    // Output row y needs the filtered rows up to y + 2 step, or to the bottom, mirrored.
    const int ready = l.arrived == height_ ? height_ : std::max(0, l.arrived - 2 * l.step);
    const bool pfstmo = density_.skip_top_contrast_bin;
    while (l.done < ready) {
        const int y_out = l.done, n = std::min(block_, ready - l.done);
        const std::vector<std::uint32_t> counts = atrous::count_rows(n, width_, [&](int r, std::uint32_t* part) {
            const int y = y_out + r;
            const float* taps[5];
            for (int k = 0; k < 5; ++k)
                taps[k] = l.filtered.data() +
                          static_cast<std::size_t>(atrous::mirror(y + (k - 2) * l.step, height_) % l.filtered_rows) * w;
            float* low = l.out.data() + static_cast<std::size_t>(r) * w;
            atrous::filter_column(taps, low, width_);
            atrous::count_row(l.raw.data() + static_cast<std::size_t>(y % l.raw_rows) * w, low, width_, pfstmo, part);
        });
        for (std::size_t i = 0; i < band_size; ++i) l.counts[i] += counts[i];
        l.done += n;
        if (f + 1 < density_.bands) push(f + 1, l.out.data(), n);
    }
}

ConditionalDensity DensityRows::finish() {
    if (rows_ != height_) throw std::logic_error("DensityRows: finish before every add_rows");
    ConditionalDensity density = density_;
    if (static_cast<std::uint64_t>(width_) * static_cast<std::uint64_t>(height_) == 0) return density;
    for (int f = 0; f < density.bands; ++f) {
        const std::vector<std::uint64_t>& counts = levels_[static_cast<std::size_t>(f)].counts;
        for (int g = 0; g < contrast_bins; ++g)
            for (int x = 0; x < node_count; ++x)
                density.at(x, g, f) += static_cast<double>(counts[static_cast<std::size_t>(g) * node_count + x]);
        atrous::finish_band(density, f);
    }
    return density;
}

}  // namespace hdrtone::tmo::m08
