// SPDX-License-Identifier: MIT
#include "hdrtone/sequence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/map.hpp"
#include "hdrtone/display.hpp"
#include "hdrtone/error.hpp"
#include "tmo/pipeline_steps.hpp"

namespace hdrtone {

SequenceToneMapper::SequenceToneMapper(const OperatorSpec& op, ParamValues values, SequenceParams params)
    : op_(op), values_(std::move(values)) {
    if (!(params.fps > 0.0) || !std::isfinite(params.fps))
        throw UsageError("--fps expects a number > 0, got " + std::to_string(params.fps));
    if (!(params.adapt_seconds >= 0.0) || !std::isfinite(params.adapt_seconds))
        throw UsageError("--adapt-seconds expects a number >= 0, got " + std::to_string(params.adapt_seconds));
    frame_seconds_ = 1.0 / params.fps;
    adapts_ = op_.apply_frame != nullptr;
    if (!adapts_ && !splits(op_, values_))
        throw UsageError(std::string(op_.name) + " cannot tone-map a sequence with these parameters: it needs "
                         "the whole image, not statistics and a pointwise map");
    alpha_ = params.adapt_seconds > 0.0 ? 1.0 - std::exp(-1.0 / (params.fps * params.adapt_seconds)) : 1.0;
}

Image SequenceToneMapper::next(Image frame, ToneMapReport* report) {
    if (adapts_) return next_adapting(std::move(frame), report);
    ToneMapPasses passes(op_, values_, frame.width(), frame.height());
    passes.prepare(frame);
    passes.gather(frame);
    while (passes.end_pass()) passes.gather(frame);
    std::vector<double>& stats = passes.stats();
    measured_ = stats;
    if (first_ || smoothed_.size() != stats.size()) {
        smoothed_ = stats;
    } else {
        for (std::size_t i = 0; i < stats.size(); ++i) {
            const double prev = smoothed_[i], x = stats[i];
            if (x == prev || alpha_ >= 1.0) {  // exactly: a still scene maps as one frame alone
                smoothed_[i] = x;
                continue;
            }
            const bool logs = i < op_.stats.size() && op_.stats[i].luminance && prev > 0.0 && x > 0.0;
            smoothed_[i] = logs ? std::exp(std::log(prev) + alpha_ * (std::log(x) - std::log(prev)))
                                : prev + alpha_ * (x - prev);
        }
    }
    first_ = false;
    stats = smoothed_;
    passes.map(frame);
    if (report) *report = passes.report();
    return frame;
}

// tone_map's pipeline (invalid values to 0, counted; exposure; the operator; the encoding)
// around the operator's own time-dependent model, which carries its state from frame to frame.
Image SequenceToneMapper::next_adapting(Image frame, ToneMapReport* report) {
    const ToneMapReport found = tmo::prepare_input(frame, values_);
    Image result = op_.apply_frame(std::move(frame), values_, op_.params, model_state_, frame_seconds_);
    if (report) *report = found;
    return tmo::finish_output(op_, std::move(result), values_);
}

std::optional<tmo::Pattanaik00State> SequenceToneMapper::adaptation() const {
    const auto* state = std::any_cast<std::optional<tmo::Pattanaik00State>>(&model_state_);
    return state ? *state : std::nullopt;
}

}  // namespace hdrtone
