// SPDX-License-Identifier: MIT
// tune_tmqi: the parameter search of `--auto`, TMQI Q on a proxy of the image.

#include "hdrtone/auto_tune.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hdrtone {

TmqiTuneResult tune_tmqi(const Image& hdr, std::span<const TuneParam> params,
                         const LdrRenderer& render, int budget, std::uint64_t max_pixels) {
    const Image proxy = reduce_for_proxy(hdr, max_pixels);
    if (proxy.width() < 11 || proxy.height() < 11) {
        throw std::invalid_argument("tune_tmqi: the proxy is " + std::to_string(proxy.width()) +
                                    "x" + std::to_string(proxy.height()) +
                                    ", smaller than TMQI's 11x11 window (raise max_pixels)");
    }
    auto score_of = [&](std::span<const double> values) {
        return tmqi(proxy, render(proxy, values));
    };
    // The search keeps the best point's values; its TmqiResult is remembered alongside so the
    // chosen render is not scored twice. The first evaluation is the start point.
    TmqiTuneResult result;
    bool first = true;
    double best_q = 0;
    const MaximiseResult found = maximise_detailed(
        params,
        [&](std::span<const double> values) {
            const TmqiResult r = score_of(values);
            if (first) {
                result.start = r;
                result.best = r;
                best_q = std::isnan(r.q) ? -std::numeric_limits<double>::infinity() : r.q;
                first = false;
            } else if (r.q > best_q) {  // the same rule as maximise: strictly higher
                result.best = r;
                best_q = r.q;
            }
            return r.q;
        },
        budget);
    result.values = found.values;
    result.evaluations = found.evaluations;
    result.proxy_width = proxy.width();
    result.proxy_height = proxy.height();
    return result;
}

}  // namespace hdrtone
