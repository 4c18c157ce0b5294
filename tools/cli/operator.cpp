// SPDX-License-Identifier: MIT
// hdrtone <operator> IN OUT [options], and hdrtone-<operator> IN OUT [options].

#include <array>
#include <iostream>
#include <new>

#include "hdrtone/error.hpp"
#include "cli/args.hpp"
#include "cli/auto.hpp"
#include "cli/batch.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/help.hpp"
#include "cli/preset.hpp"
#include "cli/sequence.hpp"
#include "cli/stream.hpp"

namespace hdrtone::cli {

namespace {

// For checking results against other tools: keep the values as they are (--encode linear
// gives the operator's own values) and write them with the format's HDR range. Operators with a
// tone curve also print or draw it.
constexpr ParamSpec hdr_output_spec{
    .name = "hdr-output", .type = ParamType::flag,
    .help = "write unclamped values with the format's HDR range (HDR PPM #MAX=), for validation"};
constexpr ParamSpec print_curve_spec{.name = "print-curve", .type = ParamType::flag,
                                     .help = "print the tone curve as a table to stderr"};
constexpr ParamSpec plot_curve_spec{.name = "plot-curve", .type = ParamType::text,
                                    .help = "draw the tone curve into this image file (format by extension)",
                                    .auto_default = "none", .text_syntax = "FILE"};
// Only for operators with tunables (OperatorSpec::tunables); see cli/auto.hpp.
constexpr ParamSpec auto_spec{
    .name = "auto", .type = ParamType::flag,
    .help = "choose the tunable parameters not given on the command line by maximising TMQI Q on a "
            "~0.5 Mpx proxy; prints the choice to stderr as options that repeat the run"};
constexpr std::array<ParamSpec, 1> plain_specs{hdr_output_spec};
constexpr std::array<ParamSpec, 2> plain_auto_specs{hdr_output_spec, auto_spec};
constexpr std::array<ParamSpec, 3> curve_specs{hdr_output_spec, print_curve_spec, plot_curve_spec};
constexpr std::array<ParamSpec, 4> curve_auto_specs{hdr_output_spec, print_curve_spec, plot_curve_spec,
                                                    auto_spec};

}  // namespace

std::span<const ParamSpec> operator_output_options(const OperatorSpec& op) {
    if (op.has_curve) return op.tunables.empty() ? std::span<const ParamSpec>(curve_specs) : curve_auto_specs;
    return op.tunables.empty() ? std::span<const ParamSpec>(plain_specs) : plain_auto_specs;
}

std::vector<OptionGroup> operator_option_groups(const OperatorSpec& op, ParamValues& values) {
    return {{"", op.params, &values},
            {"", pipeline_params(op), &values},
            {"", input_options(), &values},
            {"", output_options(), &values},
            {"", operator_output_options(op), &values},
            {"", sequence_options(), &values}};
}

ParamValues operator_defaults(const OperatorSpec& op) {
    ParamValues values = default_values(op);
    for (auto specs : {input_options(), output_options(), operator_output_options(op), sequence_options()})
        values.merge(default_values(specs));
    return values;
}

namespace {

// One input to one output: the body of `hdrtone OP IN OUT`, and of each file of a batch.
// Returns the number of pixels tone-mapped.
std::uint64_t tone_map_file(const OperatorSpec& op, std::string_view program, const std::string& in_path,
                            const std::string& out_path, ParamValues values, const ReadOptions& read,
                            const WriteOptions& out_options, const std::string& plot) {
    const WriteOptions plot_options{.range = Range::ldr};
    if (plot.empty()) {
        if (const auto streamed = stream_operator(op, values, in_path, out_path, read, out_options, program))
            return *streamed;
    }
    LoadedImage in = load(in_path, read, program);
    const std::uint64_t pixels = in.image.pixel_count();
    if (!op.tunables.empty() && values.flag("auto")) values = auto_tune(op, in.image, values, program);
    ToneMapReport found;
    Image result;
    try {
        result = tone_map(op, std::move(in.image), values, &found);
    } catch (const std::bad_alloc&) {
        throw Error(in_path, "out of memory while tone mapping with " + std::string(op.name) +
                                 " (see --max-memory)");
    }
    warn_invalid_inputs(program, in_path, found);
    print_curve(op, values, found);
    save(out_path, result, out_options, values, in_path, program);
    if (!plot.empty() && found.curve_plot)
        save(plot, found.curve_plot(640, 480), plot_options, values, in_path, program);
    return pixels;
}

}  // namespace

int run_operator(const OperatorSpec& op, std::string_view program, std::span<char* const> args) {
    return guarded(program, [&] {
        if (wants_help(args)) {
            std::cout << operator_help(op, program);
            return 0;
        }
        ParamValues values = operator_defaults(op);
        ParamValues extra;
        std::vector<OptionGroup> groups = operator_option_groups(op, values);
        auto positional = parse_command_line(args, groups, extra);
        const std::string heading = std::string(program) + " options\noperator: " + std::string(op.name);
        const std::string& preset_path = extra.text("save-preset");
        const std::string preset = preset_path.empty() ? std::string() : preset_text(heading, groups);
        if (write_preset_only(positional, extra, values.flag("force"), preset)) return 0;
        const WriteOptions out_options =
            write_options(values, values.flag("hdr-output") ? Range::hdr : Range::ldr);
        const std::string plot = op.has_curve ? values.text("plot-curve") : std::string();
        const std::uint64_t memory = tone_map_bytes_per_pixel(op) + convert_bytes_per_pixel;
        if (!extra.text("out-dir").empty()) {
            if (!plot.empty()) throw UsageError("--plot-curve writes one file; it cannot be used with --out-dir");
            const std::string format = values.choice("format").empty() ? "png" : values.choice("format");
            const ReadOptions read = read_options(values, memory);
            if (values.flag("sequence"))
                return run_sequence(op, program, positional, values, extra, read, out_options,
                                    format_extension(format), preset);
            return run_batch_command(program, positional, extra, format_extension(format), values.flag("force"),
                                     read.max_memory, preset,
                                     [&](const BatchJob& job, std::uint64_t memory_limit) {
                                         ReadOptions r = read;
                                         r.max_memory = memory_limit;
                                         return tone_map_file(op, program, job.input, job.output, values, r,
                                                              out_options, plot);
                                     });
        }
        if (values.flag("sequence")) throw UsageError("--sequence needs --out-dir DIR (the frames are the inputs)");
        expect_positional(program, positional, 2, "IN OUT [options]   (see --help)");
        check_output(positional[1], out_options, values, positional[0]);
        std::vector<std::string> inputs{positional[0]}, outputs{positional[1]};
        if (!plot.empty()) {
            format_for_path(plot);
            outputs.push_back(plot);
        }
        add_preset_files(extra, inputs, outputs);
        check_outputs(inputs, outputs, values.flag("force"));
        if (!preset_path.empty()) write_text_file(preset_path, preset);
        tone_map_file(op, program, positional[0], positional[1], values, read_options(values, memory),
                      out_options, plot);
        return 0;
    });
}

int operator_main(std::string_view op_name, int argc, char** argv) {
    install_cleanup_handlers();
    const OperatorSpec* op = find_operator(op_name);
    const std::string program = "hdrtone-" + std::string(op_name);
    if (!op) {
        std::cerr << program << ": this build has no operator " << op_name << '\n';
        return 2;
    }
    std::span<char* const> args(argv + 1, argc - 1);
    if (args.size() == 1 && std::string_view(args[0]) == "--version") {
        std::cout << program << ' ' << version_text() << '\n';
        return 0;
    }
    return run_operator(*op, program, args);
}

}  // namespace hdrtone::cli
