// SPDX-License-Identifier: MIT
#include "cli/sequence.hpp"

#include <array>
#include <new>

#include "cli/batch.hpp"
#include "cli/common.hpp"
#include "cli/stream.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/sequence.hpp"

namespace hdrtone::cli {

namespace {

constexpr std::array<ParamSpec, 3> sequence_specs{{
    {.name = "sequence",
     .type = ParamType::flag,
     .help = "batch: the inputs are frames of an animation in this order; the statistics the operator "
             "uses (log-average, white, key, percentiles) follow them smoothly over time; pattanaik00 runs its "
             "own time-dependent adaptation (the paper's time constants, not --adapt-seconds)"},
    {.name = "fps",
     .type = ParamType::real,
     .help = "--sequence: frames per second",
     .default_value = 25,
     .min = 0,
     .max = 1000,
     .min_exclusive = true},
    {.name = "adapt-seconds",
     .type = ParamType::real,
     .help = "--sequence: time constant of the adaptation (a step in the statistics is followed over "
             "about this long; 0: frame by frame); not used by pattanaik00",
     .unit = "s",
     .default_value = 0.5,
     .min = 0,
     .max = 3600},
}};

}  // namespace

std::span<const ParamSpec> sequence_options() { return sequence_specs; }

int run_sequence(const OperatorSpec& op, std::string_view program, std::span<const std::string> frames,
                 const ParamValues& values, const ParamValues& extra, const ReadOptions& read,
                 const WriteOptions& out_options, std::string_view extension, const std::string& preset) {
    if (extra.optional_number("jobs").value_or(1) > 1) throw UsageError("--sequence runs the frames one after another: drop --jobs");
    // Usage errors (an operator with nothing to smooth) before any work.
    SequenceToneMapper sequence(op, values, {.fps = values.number("fps"), .adapt_seconds = values.number("adapt-seconds")});
    return run_batch_command(program, frames, extra, extension, values.flag("force"), read.max_memory, preset,
                             [&](const BatchJob& job, std::uint64_t memory_limit) {
                                 ReadOptions r = read;
                                 r.max_memory = memory_limit;
                                 LoadedImage in = load(job.input, r, program);
                                 const std::uint64_t pixels = in.image.pixel_count();
                                 ToneMapReport found;
                                 Image result;
                                 try {
                                     result = sequence.next(std::move(in.image), &found);
                                 } catch (const std::bad_alloc&) {
                                     throw Error(job.input, "out of memory while tone mapping with " +
                                                                std::string(op.name) + " (see --max-memory)");
                                 }
                                 warn_invalid_inputs(program, job.input, found);
                                 save(job.output, result, out_options, values, job.input, program);
                                 return pixels;
                             });
}

}  // namespace hdrtone::cli
