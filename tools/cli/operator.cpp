// SPDX-License-Identifier: MIT
// hdrtone <operator> IN OUT [options], and hdrtone-<operator> IN OUT [options].

#include <array>
#include <iostream>
#include <new>

#include "hdrtone/error.hpp"
#include "cli/args.hpp"
#include "cli/auto.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/help.hpp"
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
            {"", operator_output_options(op), &values}};
}

ParamValues operator_defaults(const OperatorSpec& op) {
    ParamValues values = default_values(op);
    for (auto specs : {input_options(), output_options(), operator_output_options(op)}) values.merge(default_values(specs));
    return values;
}

int run_operator(const OperatorSpec& op, std::string_view program, std::span<char* const> args) {
    return guarded(program, [&] {
        if (wants_help(args)) {
            std::cout << operator_help(op, program);
            return 0;
        }
        ParamValues values = operator_defaults(op);
        std::vector<OptionGroup> groups = operator_option_groups(op, values);
        auto positional = parse_args(args, groups);
        expect_positional(program, positional, 2, "IN OUT [options]   (see --help)");
        const WriteOptions out_options =
            write_options(values, values.flag("hdr-output") ? Range::hdr : Range::ldr);
        check_output(positional[1], out_options, values, positional[0]);
        const std::string plot = op.has_curve ? values.text("plot-curve") : std::string();
        const WriteOptions plot_options{.range = Range::ldr};
        if (!plot.empty()) {
            format_for_path(plot);
            const std::string outputs[] = {positional[1], plot};
            check_outputs(std::span(&positional[0], 1), outputs, values.flag("force"));
        }
        if (plot.empty() && stream_operator(op, values, positional[0], positional[1], program)) return 0;
        const std::uint64_t memory = tone_map_bytes_per_pixel(op) + convert_bytes_per_pixel;
        LoadedImage in = load(positional[0], read_options(values, memory), program);
        if (!op.tunables.empty() && values.flag("auto")) values = auto_tune(op, in.image, values, program);
        ToneMapReport found;
        Image result;
        try {
            result = tone_map(op, std::move(in.image), values, &found);
        } catch (const std::bad_alloc&) {
            throw Error(positional[0], "out of memory while tone mapping with " + std::string(op.name) +
                                           " (see --max-memory)");
        }
        warn_invalid_inputs(program, positional[0], found);
        if (op.has_curve && values.flag("print-curve")) std::cerr << found.curve_table << std::flush;
        save(positional[1], result, out_options, values, positional[0], program);
        if (!plot.empty() && found.curve_plot)
            save(plot, found.curve_plot(640, 480), plot_options, values, positional[0], program);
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
