// SPDX-License-Identifier: MIT
#pragma once
// Building blocks of `--auto`: choose an operator's parameters by maximising TMQI Q
// (hdrtone/tmqi.hpp) on a small proxy of the image.
//  - reduce_for_proxy: the image area-averaged down to at most max_pixels.
//  - maximise: a deterministic derivative-free maximiser over a box of 1-3 parameters.
//  - tune_tmqi: the two together: the parameters whose 8-bit result scores the highest Q.

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "hdrtone/image.hpp"
#include "hdrtone/tmqi.hpp"

namespace hdrtone {

// Area-average downscale by the smallest integer factor k >= 1 that brings the image to at
// most max_pixels: ceil(width / k) x ceil(height / k), each pixel the mean of its k x k block
// (the blocks of the last row/column average only the pixels that exist). k = 1 returns a copy.
// Throws std::invalid_argument when max_pixels is 0. Bit-identical at every thread count.
Image reduce_for_proxy(const Image& image, std::uint64_t max_pixels = 500000);

// One parameter of the search box. log_scale: searched in log(value) (needs min > 0).
struct TuneParam {
    double min = 0;
    double max = 1;
    double start = 0;  // the default: evaluated first, and never beaten by a lower score
    bool log_scale = false;
};

struct MaximiseResult {
    std::vector<double> values;  // the best point found
    double score = 0;            // its score
    int evaluations = 0;         // calls of the score function (<= budget)
};

// Maximises score over the box: the start point, then a cell-centred grid over the box (n points
// per parameter, the largest n <= 9 with n^d <= (budget - 1) / 2), then a compass search from
// the best point (steps of half a grid cell along each parameter in order, + then -, halving the
// step when no move improves), until `budget` evaluations. A point replaces the best only with a
// strictly higher score (ties go to the earlier point; NaN scores count as -infinity), so the
// result never scores below the start. Points already evaluated are not evaluated again.
// Deterministic: the same calls in the same order on every run.
// Throws std::invalid_argument for 0 or more than 3 parameters, budget < 1, min > max,
// start outside [min, max], non-finite bounds, or a log-scale parameter with min <= 0.
MaximiseResult maximise_detailed(std::span<const TuneParam> params,
                                 const std::function<double(std::span<const double>)>& score,
                                 int budget);
std::vector<double> maximise(std::span<const TuneParam> params,
                             const std::function<double(std::span<const double>)>& score,
                             int budget);

// Produces the 8-bit RGB result (3 * proxy.pixel_count() code values, e.g. quantise_8bit of
// the display-encoded output) of the operator with the given parameter values on `proxy`.
using LdrRenderer =
    std::function<std::vector<std::uint8_t>(const Image& proxy, std::span<const double> values)>;

struct TmqiTuneResult {
    std::vector<double> values;  // the chosen parameters
    TmqiResult best;             // TMQI of the chosen parameters on the proxy
    TmqiResult start;            // TMQI of the start (default) parameters on the proxy
    int evaluations = 0;         // renders scored during the search
    int proxy_width = 0, proxy_height = 0;
};

// Maximises TMQI Q of render(proxy, values) against the proxy of hdr (reduce_for_proxy with
// max_pixels) over the box `params` with maximise(). best.q >= start.q always.
// The proxy must be at least 11x11 (tmqi's minimum): throws std::invalid_argument otherwise,
// and for a render of the wrong size; exceptions of render propagate.
TmqiTuneResult tune_tmqi(const Image& hdr, std::span<const TuneParam> params,
                         const LdrRenderer& render, int budget = 40,
                         std::uint64_t max_pixels = 500000);

}  // namespace hdrtone
