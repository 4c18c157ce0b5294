// SPDX-License-Identifier: MIT
// hdrtone <operator> IN OUT [options], and hdrtone-<operator> IN OUT [options].

#include <array>
#include <iostream>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/help.hpp"

namespace hdrtone::cli {

namespace {

// For checking results against other tools: keep the values as they are (--encode linear
// gives the operator's own values) and write them with the format's HDR range.
constexpr std::array<ParamSpec, 1> hdr_output_specs{{
    {.name = "hdr-output", .type = ParamType::flag,
     .help = "write unclamped values with the format's HDR range (HDR PPM #MAX=), for validation"},
}};

}  // namespace

std::span<const ParamSpec> operator_output_options() { return hdr_output_specs; }

int run_operator(const OperatorSpec& op, std::string_view program, std::span<char* const> args) {
    return guarded(program, [&] {
        if (wants_help(args)) {
            std::cout << operator_help(op, program);
            return 0;
        }
        ParamValues params = default_values(op);
        ParamValues in_values = default_values(input_options());
        ParamValues out_values = default_values(output_options());
        ParamValues hdr_values = default_values(hdr_output_specs);
        std::array<OptionGroup, 5> groups{{{"", op.params, &params},
                                           {"", pipeline_params(op), &params},
                                           {"", input_options(), &in_values},
                                           {"", output_options(), &out_values},
                                           {"", hdr_output_specs, &hdr_values}}};
        auto positional = parse_args(args, groups);
        expect_positional(program, positional, 2, "IN OUT [options]   (see --help)");
        const WriteOptions out_options =
            write_options(out_values, hdr_values.flag("hdr-output") ? Range::hdr : Range::ldr);
        check_output(positional[1], out_options, out_values, positional[0]);
        const std::uint64_t memory = tone_map_bytes_per_pixel(op) + convert_bytes_per_pixel;
        LoadedImage in = load(positional[0], read_options(in_values, memory), program);
        ToneMapReport found;
        Image result = tone_map(op, std::move(in.image), params, &found);
        if (found.non_finite + found.negative > 0) {
            warn(program, std::to_string(found.non_finite) + " NaN or infinite and " +
                              std::to_string(found.negative) + " negative input values were treated as 0");
        }
        save(positional[1], result, out_options, out_values, positional[0], program);
        return 0;
    });
}

int operator_main(std::string_view op_name, int argc, char** argv) {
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
