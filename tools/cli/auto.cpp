// SPDX-License-Identifier: MIT
#include "cli/auto.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "cli/common.hpp"
#include "hdrtone/auto_tune.hpp"
#include "hdrtone/color.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/stats.hpp"
#include "hdrtone/tmqi.hpp"

namespace hdrtone::cli {

namespace {

constexpr std::uint64_t proxy_pixels = 500000;
constexpr int search_budget = 40;  // renders of the proxy, the start point included

// A candidate as the command line would give it: 4 significant digits ("0.2134", "12.3").
std::string candidate_text(double v) {
    char buf[32];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 4);
    return std::string(buf, ec == std::errc() ? end : buf);
}

// A value already in `values` (a default or the user's) as short text that parses back to the
// same float: the operators' parameters are floats.
std::string value_text(double v) {
    char buf[32];
    const float f = static_cast<float>(v);
    const auto [end, ec] = static_cast<double>(f) == v ? std::to_chars(buf, buf + sizeof buf, f)
                                                       : std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, ec == std::errc() ? end : buf);
}

// Where the search starts for a parameter whose default is computed from the image: the value
// the operator's rule gives on the proxy (the statistics are those of hdrtone info: Rec. 709
// luminance, log-average with delta 1e-6 where the operators use 1e-5 or 1e-4, close enough
// for a starting point), else the middle of the range (log middle on a log scale).
double automatic_start(const OperatorSpec& op, const TunableParam& t, const Image& proxy,
                       const ParamValues& values) {
    const ImageStats s = compute_stats(proxy);
    const bool usable = s.max_luminance > 0 && s.log_average_luminance > 0;
    if (op.name == "reinhard02" && t.name == "white" && usable) {
        // The brightest pixel in scaled luminance: key * L_max / L_av (eq. 2).
        return values.number("key") * s.max_luminance / s.log_average_luminance;
    }
    if (op.name == "reinhard05" && t.name == "contrast" && usable && s.min_positive_luminance > 0 &&
        s.min_positive_luminance < s.max_luminance) {
        const double ln_max = std::log(s.max_luminance),
                     ln_min = std::log(s.min_positive_luminance);
        const double k =
            std::clamp((ln_max - std::log(s.log_average_luminance)) / (ln_max - ln_min), 0.0, 1.0);
        return 0.3 + 0.7 * std::pow(k, 1.4);
    }
    return t.log_scale ? std::sqrt(t.min * t.max) : 0.5 * (t.min + t.max);
}

}  // namespace

ParamValues auto_tune(const OperatorSpec& op, const Image& image, const ParamValues& values,
                      std::string_view program) {
    if (image.width() < 11 || image.height() < 11) {
        throw UsageError("--auto scores with TMQI, which needs at least 11x11 pixels; the input is " +
                         std::to_string(image.width()) + "x" + std::to_string(image.height()));
    }
    // The proxy of what the operators see: invalid values as 0 (tmqi needs finite values).
    Image proxy = reduce_for_proxy(image, proxy_pixels);
    for (float& v : proxy.values()) v = finite_non_negative(v);

    std::vector<const TunableParam*> tuned;
    std::vector<TuneParam> box;
    for (const TunableParam& t : op.tunables) {
        if (!values.text(t.name).empty()) continue;  // given on the command line: kept
        if (op.name == "reinhard02" && t.name == "key" && values.flag("auto-key"))
            continue;  // unused
        const std::optional<double> given = values.optional_number(t.name);
        double start = given ? *given : automatic_start(op, t, proxy, values);
        if (!std::isfinite(start))
            start = t.log_scale ? std::sqrt(t.min * t.max) : 0.5 * (t.min + t.max);
        tuned.push_back(&t);
        box.push_back({.min = t.min,
                       .max = t.max,
                       .start = std::clamp(start, t.min, t.max),
                       .log_scale = t.log_scale});
    }
    if (tuned.empty()) {
        warn(program,
             "--auto: every tunable parameter was given on the command line; nothing to tune");
        return values;
    }
    std::vector<double> start;
    for (const TuneParam& b : box) start.push_back(b.start);

    // The values a candidate is rendered with: the start point is the run without --auto
    // (automatic defaults stay automatic); any other point sets every tuned parameter.
    auto with = [&](std::span<const double> v, std::string* fragment) {
        ParamValues out = values;
        const bool is_start = std::equal(v.begin(), v.end(), start.begin(), start.end());
        for (std::size_t i = 0; i < tuned.size(); ++i) {
            const std::string_view name = tuned[i]->name;
            std::string text;
            if (!is_start) {
                text = candidate_text(v[i]);
                set_param(op, out, name, text);
            } else if (const auto given = values.optional_number(name)) {
                text = value_text(*given);
            }
            if (fragment && !text.empty())
                *fragment += (fragment->empty() ? "--" : " --") + std::string(name) + " " + text;
        }
        return out;
    };
    const LdrRenderer render = [&](const Image& p, std::span<const double> v) {
        return quantise_8bit(tone_map(op, p, with(v, nullptr)));
    };
    const TmqiTuneResult r = tune_tmqi(proxy, box, render, search_budget, proxy_pixels);
    std::vector<double> values_chosen = r.values;
    char summary[300];
    std::snprintf(summary, sizeof summary,
                  "Q %.4f on the %dx%d proxy (without --auto: %.4f), %d renders", r.best.q,
                  r.proxy_width, r.proxy_height, r.start.q, r.evaluations);
    std::string check;
    if (values_chosen != start) {
        // The proxy is not the image: an operator normalising by its extremes (reinhard05) or
        // the scales TMQI sees can rank differently at full size. Keep the choice only when the
        // full image scores at least as high as without --auto.
        Image full = image;
        for (float& v : full.values()) v = finite_non_negative(v);
        const double q_chosen =
            tmqi(full, quantise_8bit(tone_map(op, full, with(values_chosen, nullptr)))).q;
        const double q_start = tmqi(full, quantise_8bit(tone_map(op, full, values))).q;
        char line[160];
        std::snprintf(line, sizeof line, "; full image Q %.4f (without --auto: %.4f)", q_chosen,
                      q_start);
        check = line;
        if (!(q_chosen >= q_start)) {
            values_chosen = start;
            check += ", lower: the values without --auto are kept";
        }
    }
    std::string fragment;
    ParamValues chosen = with(values_chosen, &fragment);
    diagnostic(std::string(program) + ": --auto: " + (fragment.empty() ? "(the automatic defaults)" : fragment) + '\n' +
               std::string(program) + ": --auto: " + summary + check);
    return chosen;
}

}  // namespace hdrtone::cli
