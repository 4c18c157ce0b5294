// SPDX-License-Identifier: MIT
#pragma once
// The streamed path of `hdrtone <operator>` (hdrtone/stream.hpp), tried before the in-memory one.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "hdrtone/io.hpp"
#include "hdrtone/registry.hpp"

namespace hdrtone::cli {

// Tone-maps IN to OUT in bands of rows when the job allows it (files, not - ; no --auto, no
// --plot-curve; an operator that splits with these values; formats with row readers and
// writers), printing its warnings and --print-curve's table, and returns the number of pixels; nullopt when it does not,
// with nothing read or written. OUT has passed the output checks.
std::optional<std::uint64_t> stream_operator(const OperatorSpec& op, const ParamValues& values,
                                             const std::string& in, const std::string& out,
                                             const ReadOptions& read, const WriteOptions& write,
                                             std::string_view program);

}  // namespace hdrtone::cli
