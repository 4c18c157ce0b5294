// SPDX-License-Identifier: MIT
#pragma once
// Shared pieces of the commands: the options every file command takes, loading and saving
// with "-" for stdin/stdout, warnings, and turning exceptions into exit statuses.

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hdrtone/error.hpp"
#include "cli/args.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/registry.hpp"

namespace hdrtone::cli {

// --threads, --max-pixels, --force, --format, --binary, --bits, --resolution (as each command needs).
std::span<const ParamSpec> input_options();   // --threads --max-pixels --input-encoding
std::span<const ParamSpec> output_options();  // --force --format and each format's own (--binary --bits ...)
// --hdr-output, and --print-curve --plot-curve for operators with a tone curve (operator.cpp).
std::span<const ParamSpec> operator_output_options(const OperatorSpec& op);
// Every option group of `hdrtone OP`, all filling `values`, and their defaults.
std::vector<OptionGroup> operator_option_groups(const OperatorSpec& op, ParamValues& values);
ParamValues operator_defaults(const OperatorSpec& op);

// --ops of the commands that run several operators (rank, sheet), read by operator_list.
inline constexpr ParamSpec ops_option{.name = "ops",
                                      .type = ParamType::text,
                                      .help = "comma-separated operators",
                                      .auto_default = "every operator, in the order of hdrtone list",
                                      .text_syntax = "OP,OP,..."};
// The operators of an --ops value ("a,b,..."), in its order without repeats; every operator in
// registry order when `list` is empty. Throws UsageError naming an unknown name.
std::vector<const OperatorSpec*> operator_list(const std::string& list);

// Bytes per pixel a command needs besides tone mapping: the decoded image and the encoded
// output (plain-text PPM needs up to ~40 bytes per pixel).
inline constexpr std::uint64_t convert_bytes_per_pixel = 12 + 48;
// Applies --threads and returns the ReadOptions of --max-pixels and --max-memory, for a
// command needing bytes_per_pixel bytes per pixel.
ReadOptions read_options(const ParamValues& values,
                         std::uint64_t bytes_per_pixel = convert_bytes_per_pixel);
WriteOptions write_options(const ParamValues& values, Range range);

// Usage errors about OUT before any work: unknown extension, --format needed for stdout, OUT
// naming the input (unless --force in `values`).
void check_output(const std::string& path, const WriteOptions& options, const ParamValues& values,
                  const std::string& input_path);
// The same for every file one run writes (OUT, --plot-curve, --map, ...): none may be an input
// (unless `force`) or the same file as another output of the run, under any name (hard or
// symbolic links, "./x", "-" redirected). "-" is stdin for inputs, stdout for outputs.
void check_outputs(std::span<const std::string> inputs, std::span<const std::string> outputs, bool force);

LoadedImage load(const std::string& path, const ReadOptions& options, std::string_view program);
// Refuses to write over the input (unless --force) and writes atomically; "-" is stdout.
// input_path is "" when there is no input file.
void save(const std::string& path, const Image& image, const WriteOptions& options,
          const ParamValues& values, const std::string& input_path, std::string_view program);

void warn(std::string_view program, std::string_view message);
// The warning about the NaN, infinite and negative input values tone_map treated as 0 (none: no
// warning), for the in-memory, streamed and sequence paths.
void warn_invalid_inputs(std::string_view program, const std::string& in, const ToneMapReport& found);
// --print-curve: the report's curve table as a diagnostic, when the operator has a curve and
// the flag is on (in-memory and streamed paths).
void print_curve(const OperatorSpec& op, const ParamValues& values, const ToneMapReport& found);
// Diagnostics (warn(), --print-curve's table): one or more lines, without the last newline.
// They go to stderr, or to the sink while one is set (a batch's progress line, which keeps
// them from garbling it); set_diagnostic_sink(nullptr) restores stderr.
void diagnostic(std::string_view text);
void set_diagnostic_sink(std::function<void(std::string_view)> sink);

// For main(): SIGINT, SIGTERM and SIGHUP remove the temporary file of a write in progress, then
// kill the process as the signal would have (status 128 + signal); signals ignored when the tool
// started stay ignored. SIGXFSZ (a write past `ulimit -f`) is ignored, so that write() fails
// with EFBIG and the error names the output file (status 1).
void install_cleanup_handlers();

// Runs body, printing any error prefixed with `program`; returns the exit status.
int guarded(std::string_view program, const std::function<int()>& body);

// Checks the number of positional arguments; throws UsageError with the usage line.
void expect_positional(std::string_view program, std::span<const std::string> positional,
                       std::size_t count, std::string_view usage);

}  // namespace hdrtone::cli
