// SPDX-License-Identifier: MIT
// Mantiuk 2008 split into statistics and a row map (registry.hpp, StatsGatherer): two reads of
// the rows for the statistics (DensityRows: the smallest positive luminance, then the counts),
// the curve optimisation, then the curve applied to bands of rows (CurveMap). The statistics
// handed to the map are the tone curve itself (mantiuk08_stats_layout).

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "tmo/mantiuk08_model.hpp"
#include "tmo/splits.hpp"

namespace hdrtone::tmo {

namespace {

using m08::node_count;
constexpr std::size_t display_at = 0, saturation_at = node_count, first_used_at = 2 * node_count,
                      last_used_at = first_used_at + 1, iterations_at = first_used_at + 2;
static_assert(iterations_at + 1 == mantiuk08_stat_count);

std::vector<double> curve_stats(const ToneCurve& curve) {
    std::vector<double> stats(mantiuk08_stat_count);
    std::copy(curve.log_display.begin(), curve.log_display.end(), stats.begin() + display_at);
    std::copy(curve.saturation.begin(), curve.saturation.end(), stats.begin() + saturation_at);
    stats[first_used_at] = curve.first_used;
    stats[last_used_at] = curve.last_used;
    stats[iterations_at] = curve.iterations;
    return stats;
}

// The curve from its numbers (which a sequence may have smoothed: the node indices rounded).
ToneCurve stats_curve(std::span<const double> stats) {
    ToneCurve curve;
    curve.log_scene.resize(node_count);
    for (int i = 0; i < node_count; ++i) curve.log_scene[i] = m08::node_log_luminance(i);
    curve.log_display.assign(stats.begin() + display_at, stats.begin() + display_at + node_count);
    curve.saturation.assign(stats.begin() + saturation_at, stats.begin() + saturation_at + node_count);
    auto index = [&](std::size_t at) { return static_cast<int>(std::lround(stats[at])); };
    curve.first_used = std::clamp(index(first_used_at), 0, node_count);
    curve.last_used = std::clamp(index(last_used_at), 0, node_count);
    curve.iterations = std::max(index(iterations_at), 0);
    return curve;
}

class Mantiuk08Gatherer final : public StatsGatherer {
public:
    Mantiuk08Gatherer(const Mantiuk08Params& params, int width, int height)
        : params_(params), rows_(width, height, params.pixels_per_degree, params.pfstmo_statistics) {}

    void add_rows(const Image& band) override {
        if (first_read_) {
            rows_.add_floor_rows(band);
        } else {
            rows_.add_rows(band);
        }
    }
    bool next_pass() override { return std::exchange(first_read_, false); }
    std::vector<double> finish() override { return curve_stats(m08::optimise_tone_curve(rows_.finish(), params_)); }
    std::uint64_t work_bytes() const override { return rows_.work_bytes(); }

private:
    Mantiuk08Params params_;
    m08::DensityRows rows_;
    bool first_read_ = true;
};

class Mantiuk08Mapper final : public RowMapper {
public:
    Mantiuk08Mapper(ToneCurve curve, const DisplayModel& display)
        : curve_(std::move(curve)), display_(display), map_(curve_, display_) {}

    void map_rows(Image& band) const override { map_.map_rows(band); }
    void describe(ToneMapReport& report) const override {
        report.curve_table = tone_curve_table(curve_, display_);
        report.curve_plot = [curve = curve_, display = display_](int w, int h) {
            return plot_tone_curve(curve, display, w, h);
        };
    }

private:
    ToneCurve curve_;
    DisplayModel display_;
    m08::CurveMap map_;
};

}  // namespace

std::unique_ptr<StatsGatherer> mantiuk08_gatherer(const Mantiuk08Params& params, int width, int height) {
    return std::make_unique<Mantiuk08Gatherer>(params, width, height);
}

std::unique_ptr<RowMapper> mantiuk08_mapper(std::span<const double> stats, const DisplayModel& display) {
    return std::make_unique<Mantiuk08Mapper>(stats_curve(stats), display);
}

}  // namespace hdrtone::tmo
