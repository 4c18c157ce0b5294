// SPDX-License-Identifier: MIT
#include "cli/batch.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <iostream>
#include <map>
#include <new>

#include "cli/common.hpp"
#include "cli/preset.hpp"
#include "cli/progress.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone::cli {

namespace {

// The temporary-file table of the atomic writer has 8 slots (src/io/files.cpp); more writes
// at once than that would leave a temporary file behind on SIGINT.
constexpr int max_concurrent_writes = 8;

constexpr std::array<ParamSpec, 4> batch_specs{{
    {.name = "out-dir",
     .type = ParamType::text,
     .help = "batch: every positional argument is an input, written to DIR/<stem>.<format> (DIR is "
             "created if missing)",
     .auto_default = "none: IN OUT",
     .text_syntax = "DIR"},
    {.name = "jobs",
     .type = ParamType::integer,
     .help = "batch: files processed at once, each single-threaded (1: one after another, the "
             "threads inside each)",
     .auto_default = "--threads when there are at least that many files, else 1",
     .min = 1,
     .max = max_concurrent_writes},
    {.name = "progress",
     .type = ParamType::flag,
     .help = "batch: draw the progress line on stderr even when it is not a terminal"},
    {.name = "quiet",
     .type = ParamType::flag,
     .help = "batch: no progress line and no warnings (failures are still reported)"},
}};

BatchResult attempt(const BatchJob& job, std::uint64_t memory, const BatchJobFn& run) {
    BatchResult r;
    try {
        r.pixels = run(job, memory);
        r.ok = true;
    } catch (const Error& e) {
        r.message = e.what();
    } catch (const std::bad_alloc&) {
        r.message = job.input + ": out of memory";
    } catch (const std::exception& e) {
        r.message = job.input + ": " + e.what();
    }
    return r;
}

}  // namespace

std::span<const ParamSpec> batch_options() { return batch_specs; }

std::string batch_help() {
    return "\nbatch: with --out-dir DIR every positional argument is an input, written to\n"
           "DIR/<input's stem>.<extension of --format>; DIR is created if missing. Two inputs with "
           "the\n"
           "same stem, or an output that is an input, are usage errors before any work. A file "
           "that\n"
           "fails does not stop the others: each failure is reported at the end as\n"
           "\"PROGRAM: FILE: message\", and the exit status is 1 if any failed. Files run\n"
           "at once, as many as --threads, each single-threaded, when there are at least that many;\n"
           "else one after another with the threads inside each (--jobs N chooses N at once,\n"
           "--jobs 1 one after another). Files at once share --max-memory (1/N each; a file\n"
           "refused with its share runs again alone afterwards).\n"
           "On a terminal stderr shows one line redrawn in place: files done, pixels per second "
           "and\n"
           "time left (--progress forces it, --quiet removes it and the warnings).\n"
           "\npresets: --preset FILE applies the options in FILE (one \"name = value\" a line, "
           "without\n"
           "the dashes; lines starting with # are comments; switches take true or false) before "
           "the\n"
           "command line's, which win. --save-preset FILE writes every option that differs from "
           "its\n"
           "default in that form, once the command line is checked (alone, without files, it only\n"
           "writes FILE).\n";
}

std::vector<BatchJob> batch_jobs(std::span<const std::string> inputs, const std::string& out_dir,
                                 std::string_view extension) {
    if (inputs.empty()) throw UsageError("--out-dir needs at least one input file");
    std::vector<BatchJob> jobs;
    std::map<std::string, std::size_t> by_name;
    for (const std::string& in : inputs) {
        if (in == "-") throw UsageError("stdin (-) cannot be an input of a batch (--out-dir)");
        const std::string stem = std::filesystem::path(in).stem().string();
        if (stem.empty() || stem == "." || stem == "..")
            throw UsageError("input " + quote_name(in) +
                             " has no file name to name its output after");
        const std::string out =
            (std::filesystem::path(out_dir) / (stem + std::string(extension))).string();
        auto [it, fresh] = by_name.emplace(out, jobs.size());
        if (!fresh) {
            throw UsageError("inputs " + quote_name(jobs[it->second].input) + " and " +
                             quote_name(in) + " would both be written to " + quote_name(out) +
                             "; rename one");
        }
        jobs.push_back({in, out});
    }
    return jobs;
}

int batch_jobs_at_once(std::optional<double> jobs_option, std::size_t files) {
    if (jobs_option) return static_cast<int>(*jobs_option);
    // Files at once, each single-threaded, were 6-27 % faster than one after another with the
    // pool inside each on the real images and 9-15 % on 8 MP files, at up to twice the memory
    // (bench/results/2026-12-18_batch.md, quiet machine). With fewer files than threads the pool
    // inside each file keeps every core busy instead.
    const int threads = thread_limit();
    return files >= static_cast<std::size_t>(threads) ? threads : 1;
}

std::vector<BatchResult> run_in_order(std::span<const BatchJob> jobs, std::uint64_t memory,
                                      const BatchJobFn& run, const BatchDoneFn& done) {
    std::vector<BatchResult> results;
    results.reserve(jobs.size());
    for (std::size_t i = 0; i < jobs.size(); ++i) {
        results.push_back(attempt(jobs[i], memory, run));
        done(i, results.back());
    }
    return results;
}

std::vector<BatchResult> run_batch(std::span<const BatchJob> jobs, const BatchPlan& plan,
                                   const BatchJobFn& run, const BatchDoneFn& done) {
    // No more files at once than --threads allows threads.
    const int threads = thread_limit();
    const int at_once = std::min(
        {std::clamp(plan.jobs, 1, max_concurrent_writes), threads, static_cast<int>(jobs.size())});
    if (at_once <= 1) return run_in_order(jobs, plan.memory, run, done);
    std::vector<BatchResult> results(jobs.size());
    const std::uint64_t share = plan.memory / static_cast<std::uint64_t>(at_once);
    // Each job on one pool thread; its own parallel loops then run inline (single-threaded).
    set_thread_limit(at_once);
    try {
        parallel_for(static_cast<int>(jobs.size()), [&](int i) {
            const auto k = static_cast<std::size_t>(i);
            results[k] = attempt(jobs[k], share, run);
            if (results[k].ok) done(k, results[k]);
        });
    } catch (...) {
        set_thread_limit(threads);
        throw;
    }
    set_thread_limit(threads);
    // Failures again, alone with the whole budget and the whole pool: a file too big for its
    // share succeeds now, a broken one fails with the same message.
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        if (results[k].ok) continue;
        results[k] = attempt(jobs[k], plan.memory, run);
        done(k, results[k]);
    }
    return results;
}

std::string format_extension(std::string_view format) {
    const Format* f = find_format(format);
    return f && !f->extensions.empty() ? std::string(f->extensions.front()) : std::string();
}

int run_batch_command(std::string_view program, std::span<const std::string> inputs,
                      const ParamValues& extra, std::string_view extension, bool force,
                      std::uint64_t memory, const std::string& preset, const BatchJobFn& run) {
    const std::string& out_dir = extra.text("out-dir");
    const std::vector<BatchJob> jobs = batch_jobs(inputs, out_dir, extension);
    std::vector<std::string> all_inputs(inputs.begin(), inputs.end());
    std::vector<std::string> outputs;
    for (const BatchJob& j : jobs) outputs.push_back(j.output);
    add_preset_files(extra, all_inputs, outputs);
    check_outputs(all_inputs, outputs, force);
    const std::string& preset_path = extra.text("save-preset");
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec || !std::filesystem::is_directory(out_dir))
        throw Error(out_dir,
                    "cannot create the output folder" + (ec ? ": " + ec.message() : std::string()));
    if (!preset_path.empty()) write_text_file(preset_path, preset);

    const BatchPlan plan{.jobs = batch_jobs_at_once(extra.optional_number("jobs"), jobs.size()), .memory = memory};
    std::vector<BatchResult> results;
    {
        Progress progress(program, jobs.size(),
                          Progress::choose(extra.flag("progress"), extra.flag("quiet")));
        set_diagnostic_sink([&](std::string_view text) { progress.message(text); });
        try {
            results = run_batch(jobs, plan, run, [&](std::size_t, const BatchResult& r) {
                progress.file_done(r.ok ? r.pixels : 0);
            });
        } catch (...) {
            set_diagnostic_sink(nullptr);
            throw;
        }
        set_diagnostic_sink(nullptr);
    }  // the progress line ends before the report
    return report_batch(program, results);
}

int report_batch(std::string_view program, std::span<const BatchResult> results) {
    int status = 0;
    for (const BatchResult& r : results) {
        if (r.ok) continue;
        std::cerr << program << ": " << r.message << '\n';
        status = 1;
    }
    return status;
}

}  // namespace hdrtone::cli
