// SPDX-License-Identifier: MIT
// The common pipeline around every operator: --exposure before it, --encode after it (for
// display-linear operators). Declared once here, so the CLI's parsing, help and `list` and
// the tests all see the same parameters for every operator.

#include <array>
#include <bit>
#include <cstdint>
#include <charconv>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/fast_math.hpp"
#include "core/map.hpp"
#include "tmo/pipeline_steps.hpp"
#include "hdrtone/color.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"
#include "hdrtone/registry.hpp"

namespace hdrtone {

namespace {

constexpr std::string_view encode_syntax = "srgb|gamma:G|linear";

// "" when `text` is an encoding, else what was expected.
std::string check_encoding(std::string_view text) {
    if (text == "srgb" || text == "linear") return {};
    if (text.substr(0, 6) == "gamma:") {
        const std::string_view g = text.substr(6);
        double v = 0;
        auto [end, ec] = std::from_chars(g.data(), g.data() + g.size(), v);
        if (!g.empty() && ec == std::errc() && end == g.data() + g.size() && std::isfinite(v) && v > 0)
            return {};
        return "gamma:G with a number G > 0 (e.g. gamma:2.2)";
    }
    return "srgb, gamma:G (G > 0) or linear";
}

constexpr ParamSpec exposure_param{
    .name = "exposure",
    .help = "exposure: the input is multiplied by 2^EV before the operator",
    .unit = "EV",
    .default_value = 0,
    .min = -64,
    .max = 64,
};
constexpr ParamSpec encode_param{
    .name = "encode",
    .type = ParamType::text,
    .help = "display transfer of the result: the sRGB curve, v^(1/G), or none",
    .default_choice = "srgb",
    .text_syntax = encode_syntax,
    .check_text = check_encoding,
};
constexpr std::array<ParamSpec, 2> linear_pipeline{exposure_param, encode_param};
constexpr std::array<ParamSpec, 1> encoded_pipeline{exposure_param};

inline float unit_clamp(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }

// NaN, infinite and negative values, counted with deterministic per-chunk partial sums.
ToneMapReport count_invalid(const Image& image) {
    return parallel_reduce_rows(image.height(), image.width(), ToneMapReport{}, [&](const RowChunk& c) {
        ToneMapReport r;
        for (int y = c.y0; y < c.y1; ++y) {
            const auto row = image.row(y);
            // A quick screen first (it vectorises): as unsigned integers, the bits of every
            // finite float >= +0 are below those of +inf; NaN, infinities and anything with the
            // sign bit set (-0 too, which the exact count below does not count) are not.
            std::uint32_t suspect = 0;
            for (float v : row) suspect |= std::bit_cast<std::uint32_t>(v) >= 0x7f800000u;
            if (!suspect) continue;
            for (float v : row) {
                const bool finite = std::isfinite(v);
                r.non_finite += !finite;
                r.negative += finite && v < 0.0f;
            }
        }
        return r;
    }, [](ToneMapReport a, const ToneMapReport& r) {
        a.non_finite += r.non_finite;
        a.negative += r.negative;
        return a;
    });
}

}  // namespace

std::span<const ParamSpec> pipeline_params(const OperatorSpec& op) {
    if (op.output == OutputKind::display_linear) return linear_pipeline;
    return encoded_pipeline;
}

Encoding parse_encoding(std::string_view text) {
    if (std::string expected = check_encoding(text); !expected.empty())
        throw UsageError("--encode expects " + expected + ", got \"" + std::string(text) + "\"");
    if (text == "srgb") return {.kind = Encoding::Kind::srgb};
    if (text == "linear") return {.kind = Encoding::Kind::linear};
    double g = 0;
    std::from_chars(text.data() + 6, text.data() + text.size(), g);
    return {.kind = Encoding::Kind::gamma, .gamma = g};
}

std::uint64_t tone_map_bytes_per_pixel(const OperatorSpec& op) {
    // The image itself (the pipeline and the operators work in place) and the operator's planes.
    return 3 * sizeof(float) + op.work_bytes_per_pixel;
}

int stats_band_rows(int width) { return row_chunk(0, std::numeric_limits<int>::max(), width).y1; }

bool splits(const OperatorSpec& op, const ParamValues& values) {
    const Scope scope = scope_of(op, values);
    if (scope == Scope::pointwise) return true;
    // A gatherer of a 1x1 image only to ask whether these parameters split: cheap.
    return scope == Scope::global && op.gather && op.mapper && op.gather(values, op.params, 1, 1);
}

ToneMapPasses::ToneMapPasses(const OperatorSpec& op, const ParamValues& values, int width, int height)
    : op_(op), values_(values) {
    if (scope_of(op, values) != Scope::pointwise) {
        if (op.gather && op.mapper) gatherer_ = op.gather(values_, op.params, width, height);
        if (!gatherer_) throw std::logic_error(std::string(op.name) + " does not split with these parameters");
    }
    done_ = !gatherer_;
    first_pass_ = true;
}

ToneMapPasses::~ToneMapPasses() = default;

void ToneMapPasses::prepare(Image& band) {
    prepared_ = true;
    bool dirty = report_.non_finite || report_.negative;
    if (first_pass_) {
        const ToneMapReport found = count_invalid(band);
        report_.non_finite += found.non_finite;
        report_.negative += found.negative;
        dirty = found.non_finite || found.negative;
    }
    tmo::clean_and_expose(band, values_.number("exposure"), dirty);
}

void ToneMapPasses::gather(const Image& band) {
    if (gatherer_) gatherer_->add_rows(band);
}

bool ToneMapPasses::end_pass() {
    // The invalid values are counted during the first read of the rows, whatever it was for
    // (pointwise operators have no statistics pass: their map pass counts).
    if (prepared_) first_pass_ = false;
    if (done_) return false;
    if (gatherer_->next_pass()) return true;
    stats_ = gatherer_->finish();
    done_ = true;
    return false;
}

std::vector<double>& ToneMapPasses::stats() { return stats_; }

std::uint64_t ToneMapPasses::work_bytes() const { return gatherer_ ? gatherer_->work_bytes() : 0; }

void ToneMapPasses::map(Image& band) {
    if (!done_) throw std::logic_error("ToneMapPasses::map before the last statistics pass");
    if (gatherer_) {
        if (!mapper_) {
            mapper_ = op_.mapper(stats_, values_, op_.params);
            mapper_->describe(report_);
        }
        mapper_->map_rows(band);
    } else {
        band = op_.apply(std::move(band), values_, op_.params, report_);
    }
    band = tmo::finish_output(op_, std::move(band), values_);
}

Image tone_map(const OperatorSpec& op, Image image, const ParamValues& values, ToneMapReport* report) {
    if (splits(op, values)) {
        // The passes streaming runs, over one band: the same values by construction.
        ToneMapPasses passes(op, values, image.width(), image.height());
        passes.prepare(image);
        passes.gather(image);
        while (passes.end_pass()) passes.gather(image);
        passes.map(image);
        if (report) *report = passes.report();
        return image;
    }
    ToneMapReport local;
    ToneMapReport& found = report ? *report : local;
    found = tmo::prepare_input(image, values);
    Image result = op.apply(std::move(image), values, op.params, found);
    return tmo::finish_output(op, std::move(result), values);
}

void tmo::clean_and_expose(Image& image, double ev, bool dirty) {
    if (ev == 0.0 && !dirty) return;
    const float scale = static_cast<float>(std::exp2(ev));
    constexpr float largest = std::numeric_limits<float>::max();
    map_values_in_place(image, [=](float v) { return v > 0.0f && v <= largest ? std::min(v * scale, largest) : 0.0f; });
}

ToneMapReport tmo::prepare_input(Image& image, const ParamValues& values) {
    const ToneMapReport found = count_invalid(image);
    clean_and_expose(image, values.number("exposure"), found.non_finite || found.negative);
    return found;
}

Image tmo::finish_output(const OperatorSpec& op, Image result, const ParamValues& values) {
    if (op.output == OutputKind::display_encoded) {
        // The operators are written for finite inputs; keep their rare overflows out of files.
        map_values_in_place(result, [](float v) { return std::isfinite(v) ? v : 0.0f; });
        result.set_kind(ImageKind::display_encoded);
        return result;
    }
    return to_display(std::move(result), parse_encoding(values.text("encode")));
}

Image to_display(Image result, const Encoding& e) {
    switch (e.kind) {
        case Encoding::Kind::linear:
            map_values_in_place(result, [](float v) { return std::isfinite(v) ? v : 0.0f; });
            break;
        // fast_math.hpp's array versions, within 0.55 ulp of the formulas in double; NaN,
        // negative and zero values give 0, and the clamp takes +inf to 1.
        case Encoding::Kind::srgb:
            map_rows_in_place(result, [](std::span<float> row) {
                fast_srgb_encode_in_place(row);
                for (float& v : row) v = unit_clamp(v);
            });
            break;
        case Encoding::Kind::gamma: {
            const float inv = static_cast<float>(1.0 / e.gamma);
            map_rows_in_place(result, [=](std::span<float> row) {
                fast_pow_in_place(row, inv);
                for (float& v : row) v = unit_clamp(v);
            });
            break;
        }
    }
    result.set_kind(ImageKind::display_encoded);
    return result;
}

}  // namespace hdrtone
