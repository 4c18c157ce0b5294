// SPDX-License-Identifier: MIT
#pragma once
// The steps tone_map puts around every operator (pipeline.cpp), for the callers that run an
// operator's own code between them: ToneMapPasses and SequenceToneMapper's time-dependent
// model.

#include "hdrtone/registry.hpp"

namespace hdrtone::tmo {

// NaN, infinities and negative values to 0 (when `dirty`: the image may hold any) and
// --exposure ev, in place; exposure never overflows to infinity.
void clean_and_expose(Image& image, double ev, bool dirty);
// The invalid values counted, then clean_and_expose with the values' --exposure.
ToneMapReport prepare_input(Image& image, const ParamValues& values);
// After the operator: display-encoded results kept finite, display-linear ones through
// --encode.
Image finish_output(const OperatorSpec& op, Image result, const ParamValues& values);

}  // namespace hdrtone::tmo
