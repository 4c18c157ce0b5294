// SPDX-License-Identifier: MIT
#pragma once
// Running one command over many files (`hdrtone OP IN... --out-dir DIR`): the options, the
// output names, the checks made before any work, and the runner. A file that fails does not
// stop the others; the failures are collected, in input order, for the report at the end.

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hdrtone/registry.hpp"

namespace hdrtone::cli {

// --out-dir, --jobs, --progress, --quiet.
std::span<const ParamSpec> batch_options();
// The help paragraph on the batch form, shared by the operators' and convert's help.
std::string batch_help();

struct BatchJob {
    std::string input;
    std::string output;
};

// DIR/<stem of each input>.<extension>. Usage errors before any work: "-" as an input, two
// inputs with the same output name (both named).
std::vector<BatchJob> batch_jobs(std::span<const std::string> inputs, const std::string& out_dir,
                                 std::string_view extension);

struct BatchResult {
    bool ok = false;
    std::string message;       // the error text when !ok
    std::uint64_t pixels = 0;  // what the job reported, for the progress
};

// Runs a job: reads job.input with a memory limit of memory_limit bytes (what the job may use
// while others run beside it), writes job.output; returns the pixel count; throws on failure.
using BatchJobFn = std::function<std::uint64_t(const BatchJob& job, std::uint64_t memory_limit)>;
// Called once per job when it is finished (from the thread that ran it; serialise output).
using BatchDoneFn = std::function<void(std::size_t index, const BatchResult& result)>;

struct BatchPlan {
    // Files run at once (at most thread_limit()), each single-threaded, on the thread pool; 1:
    // one after another, each with the whole pool inside.
    int jobs = 1;
    // --max-memory: concurrent jobs share it (each gets memory / jobs); a job refused with its
    // share runs again alone afterwards with the whole of it, so the limits of jobs running at
    // the same time never add up to more than this.
    std::uint64_t memory = 0;
};

// Every job once (a retried job reports only its last attempt); results in input order.
// --jobs: the number given, or without it thread_limit() files at once when there are at least
// that many files, else 1.
int batch_jobs_at_once(std::optional<double> jobs_option, std::size_t files);

std::vector<BatchResult> run_batch(std::span<const BatchJob> jobs, const BatchPlan& plan,
                                   const BatchJobFn& run, const BatchDoneFn& done);

// Strictly one after another in input order, the pool inside each, `done` after each before
// the next starts: for modes that carry state from one file to the next (frames of a sequence).
std::vector<BatchResult> run_in_order(std::span<const BatchJob> jobs, std::uint64_t memory,
                                      const BatchJobFn& run, const BatchDoneFn& done);

// The extension of the format named `format` (from --format), "" when there is none.
std::string format_extension(std::string_view format);

// The batch form of a file command once its options are parsed (`extra` holds the batch and
// preset options): every output and --save-preset checked before any work (none an input
// unless `force`, none the same file as another), DIR created, the preset (`preset`, "" for
// none) written, then `run` on every file with the progress line and the failures reported.
// Returns the exit status.
int run_batch_command(std::string_view program, std::span<const std::string> inputs,
                      const ParamValues& extra, std::string_view extension, bool force,
                      std::uint64_t memory, const std::string& preset, const BatchJobFn& run);

// The end of a batch: every failure as "PROGRAM: message" on stderr (the message names the
// file); returns the exit status, 1 if any failed.
int report_batch(std::string_view program, std::span<const BatchResult> results);

}  // namespace hdrtone::cli
