// SPDX-License-Identifier: MIT
#include "cli/stream.hpp"

#include "cli/common.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/stream.hpp"

namespace hdrtone::cli {

std::optional<std::uint64_t> stream_operator(const OperatorSpec& op, const ParamValues& values,
                                             const std::string& in, const std::string& out,
                                             const ReadOptions& read, const WriteOptions& write,
                                             std::string_view program) {
    if (in == "-" || out == "-") return std::nullopt;  // standard input is read into memory as before
    if (!op.tunables.empty() && values.flag("auto")) return std::nullopt;  // tunes on the whole image
    // The plot is written by the in-memory path; the table comes with the streamed report too.
    if (op.has_curve && !values.text("plot-curve").empty()) return std::nullopt;
    if (!splits(op, values)) return std::nullopt;
    std::optional<StreamResult> done;
    try {
        done = tone_map_file(op, values, in, out, read, write);
    } catch (const std::bad_alloc&) {
        throw Error(in, "out of memory while streaming with " + std::string(op.name) + " (see --max-memory)");
    }
    if (!done) return std::nullopt;
    for (const std::string& w : done->read_warnings) warn(program, w);
    warn_invalid_inputs(program, in, done->report);
    print_curve(op, values, done->report);
    for (const std::string& w : done->write.warnings) warn(program, quote_name(out) + ": " + w);
    return static_cast<std::uint64_t>(done->width) * static_cast<std::uint64_t>(done->height);
}

}  // namespace hdrtone::cli
