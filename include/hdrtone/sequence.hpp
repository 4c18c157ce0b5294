// SPDX-License-Identifier: MIT
#pragma once
// Tone mapping the frames of an animation one at a time with the statistics a global operator
// uses (log-average, white, key, percentiles: OperatorSpec::stats) smoothed over time, so a
// light switching on does not make the whole picture jump (issue 16, --sequence).
//
// The smoothing is a leaky integrator, s_k = s_{k-1} + alpha (x_k - s_{k-1}) with
// alpha = 1 - exp(-dt / tau), dt = 1 / fps the frame interval and tau = adapt_seconds the time
// constant: a step in the statistics is followed over about tau seconds, the k-th frame after it
// having moved 1 - (1 - alpha)^k of the way. Statistics marked StatSpec::luminance are smoothed
// in the log domain (as the eye adapts: in ratios), when both values are positive. The first
// frame is taken as it is. tau = 0 turns the smoothing off (frame by frame).
//
// An operator with a time-dependent model of its own (OperatorSpec::apply_frame) is driven by
// it instead. pattanaik00's (Pattanaik et al. 2000, section 4): its
// adaptation state (cone and rod adaptation luminances, bleaching) follows each frame's static
// state with the paper's time constants (80 ms / 150 ms, bleaching 110 s / 400 s), one step of
// 1 / fps per frame; adapt_seconds does not apply to it. The first frame is the static result.
//
//   hdrtone::SequenceToneMapper seq(*hdrtone::find_operator("reinhard02"), values, {.fps = 25});
//   for (auto& frame : frames) write(seq.next(std::move(frame)));

#include <any>
#include <optional>
#include <vector>

#include "hdrtone/registry.hpp"
#include "hdrtone/tmo/pattanaik00.hpp"

namespace hdrtone {

struct SequenceParams {
    double fps = 25.0;           // frames per second, > 0
    double adapt_seconds = 0.5;  // tau, >= 0
};

class SequenceToneMapper {
public:
    // Throws UsageError when `op` does not split with `values` (local operators, reinhard02
    // --auto-key) or the parameters are out of range. Pointwise operators have nothing to
    // smooth: their frames are tone-mapped as tone_map does.
    SequenceToneMapper(const OperatorSpec& op, ParamValues values, SequenceParams params = {});

    // The next frame, tone-mapped with the smoothed statistics (the statistics of this frame
    // alone for the first). Frames may change size.
    Image next(Image frame, ToneMapReport* report = nullptr);

    // The statistics the last frame was mapped with (OperatorSpec::stats order), and the ones
    // it had on its own.
    const std::vector<double>& smoothed() const { return smoothed_; }
    const std::vector<double>& measured() const { return measured_; }
    // alpha of the leaky integrator.
    double alpha() const { return alpha_; }
    // The state of the operator's own time-dependent model after the last frame
    // (OperatorSpec::apply_frame; empty before the first frame and for operators without one).
    const std::any& model_state() const { return model_state_; }
    // pattanaik00: its adaptation state the last frame was mapped with (empty before the first
    // frame and for the other operators).
    std::optional<tmo::Pattanaik00State> adaptation() const;

private:
    Image next_adapting(Image frame, ToneMapReport* report);

    const OperatorSpec& op_;
    ParamValues values_;
    double alpha_ = 1.0;
    double frame_seconds_ = 1.0 / 25.0;
    bool adapts_ = false;  // the operator has its own time-dependent model (apply_frame)
    bool first_ = true;
    std::any model_state_;
    std::vector<double> smoothed_, measured_;
};

}  // namespace hdrtone
