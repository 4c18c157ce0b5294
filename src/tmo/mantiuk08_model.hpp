// SPDX-License-Identifier: MIT
#pragma once
// Internals of Mantiuk 2008 (include/hdrtone/tmo/mantiuk08.hpp), one file per stage:
// mantiuk08_stats.cpp (image statistics; mantiuk08_stats_rows.cpp the same from rows),
// mantiuk08_visual.cpp (transducer and CSF),
// mantiuk08_curve.cpp (the quadratic program), mantiuk08_display.cpp (display model),
// mantiuk08_apply.cpp (curve and colour applied to the pixels), mantiuk08_plot.cpp (table, plot).

#include <cstdint>
#include <vector>

#include "core/plane.hpp"
#include "hdrtone/image.hpp"
#include "hdrtone/tmo/mantiuk08.hpp"

namespace hdrtone::tmo::m08 {

// Tone-curve nodes: log10 luminance from -8 to 8 in steps of 0.1 (paper, section 5).
inline constexpr double log_min = -8;
inline constexpr double log_max = 8;
inline constexpr double node_step = 0.1;
inline constexpr int node_count = 161;
// Band-pass contrasts G (log10) in bins of 0.1 over [-0.7, 0.7].
inline constexpr double contrast_max = 0.7;
inline constexpr int contrast_bins = 15;
inline constexpr int contrast_centre = 7;  // the bin of G = 0
// Approximate discrimination threshold in log10 units: contrasts between it and half a bin
// are counted in the +-1 bins, so that faint but visible texture is not lost (section 5).
inline constexpr double discrimination_threshold = 0.0043;
// Luminance limits (cd/m^2) of the statistics, as in the paper's 10^-8 .. 10^8 node range.
inline constexpr double luminance_floor = 1e-8;
inline constexpr double luminance_ceiling = 1e8;

inline double node_log_luminance(int i) { return log_min + node_step * i; }

// Number of bands: band f has the frequency 0.5 ppd / 2^f cycles per degree; bands are added
// until one is at or below 3 cycles/degree (that one included).
int band_count(double pixels_per_degree);
double band_frequency(int band, double pixels_per_degree);

// The conditional probability of contrast given background luminance, per band (paper eq. 9),
// as counts C(x, g, f): x the background node, g the contrast bin, f the band.
struct ConditionalDensity {
    int bands = 0;
    std::vector<double> counts;          // bands * contrast_bins * node_count, x fastest
    double total = 0;                    // sum of every count outside the centre (G = 0) bin
    bool skip_top_contrast_bin = false;  // pfstmo's neighbour range (see Mantiuk08Params)
    double pixels_per_degree = 30;

    double at(int x, int g, int f) const {
        return counts[(static_cast<std::size_t>(f) * contrast_bins + g) * node_count + x];
    }
    double& at(int x, int g, int f) {
        return counts[(static_cast<std::size_t>(f) * contrast_bins + g) * node_count + x];
    }
};

// Statistics of the luminance of `image` over an a-trous stack of low-pass images.
ConditionalDensity conditional_density(const Image& image, double pixels_per_degree,
                                       bool pfstmo_statistics);
// The statistics of an empty image: every count 0.
ConditionalDensity empty_density(double pixels_per_degree, bool pfstmo_statistics);

// conditional_density's counts from the rows of a width x height image, top to bottom in bands
// of any height, read twice: the smallest positive luminance (add_floor_rows), then the
// counts (add_rows), the same bits as conditional_density. Band f's low-pass image is made
// row by row from a window of 4 * 2^f + 1 rows of band f - 1's (rows, then columns), so the
// memory is O(width * 2^bands) rows, whatever the height; images shorter than a window are
// filtered whole (the window is the image), where the mirrored taps may loop.
class DensityRows {
public:
    DensityRows(int width, int height, double pixels_per_degree, bool pfstmo_statistics);
    ~DensityRows();
    DensityRows(DensityRows&&) noexcept;
    DensityRows& operator=(DensityRows&&) noexcept;

    void add_floor_rows(const Image& band);  // first read
    void add_rows(const Image& band);        // second read
    ConditionalDensity finish();             // after the second read
    // The bytes the windows hold during the second read (allocated at its first band).
    std::uint64_t work_bytes() const;

private:
    struct Level;
    void start();
    void push(int f, const float* rows, int count);
    int width_, height_;
    int block_;  // rows per step through the levels
    ConditionalDensity density_;
    float smallest_;
    int floor_rows_ = 0, rows_ = 0;
    Plane input_;  // a block of log10 luminance, band 0's input
    std::vector<Level> levels_;
};

// Contrast transducer (paper eq. 6, fitted to the Mantiuk 2006 transducer): the response to a
// log10 contrast G seen with sensitivity S.
double transducer(double contrast, double sensitivity);
// Daly's CSF (Daly 1993, as used by the paper eq. 7), peak sensitivity scaled by 250, for a
// spatial frequency in cycles/degree and an adaptation luminance in cd/m^2.
double csf(double frequency, double adaptation_luminance);

// The quadratic program of section 5, iterated until the curve stops changing.
ToneCurve optimise_tone_curve(const ConditionalDensity& density, const Mantiuk08Params& params);

// The curve with the colour correction and the inverse display model, as tables built once,
// mapping bands of rows in place (apply_tone_curve; the split's RowMapper).
class CurveMap {
public:
    CurveMap(const ToneCurve& curve, const DisplayModel& display);
    void map_rows(Image& band) const;

private:
    std::vector<float> table_l_, table_s_;  // L_out and s per 1/32 node of log10 luminance
    float offset_, gain_, inv_gamma_;
};

// Maps every pixel through the curve with the colour correction and the inverse display model.
Image apply_tone_curve(Image image, const ToneCurve& curve, const DisplayModel& display);

}  // namespace hdrtone::tmo::m08
