// SPDX-License-Identifier: MIT
// hdrtone convert IN OUT: rewrite an image in another format, keeping its HDR values; and
// hdrtone scene OUT: write the bundled sample scene.

#include <array>
#include <charconv>
#include <iostream>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/help.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/scene.hpp"

namespace hdrtone::cli {

namespace {

constexpr std::array<ParamSpec, 2> scene_specs{{
    {.name = "width", .type = ParamType::integer, .help = "image width", .unit = "pixels",
     .default_value = 640, .min = 1, .max = 65536},
    {.name = "height", .type = ParamType::integer, .help = "image height", .unit = "pixels",
     .default_value = 400, .min = 1, .max = 65536},
}};

}  // namespace

int run_convert(std::span<char* const> args) {
    constexpr std::string_view program = "hdrtone convert";
    return guarded(program, [&] {
        if (wants_help(args)) {
            std::cout << "usage: hdrtone convert IN OUT [options]\n\nRewrites IN in the format of OUT's "
                         "extension, keeping the HDR values\n(HDR PPM: #MAX= and colour resolution c).\n\n"
                         "options:\n"
                      << options_help(input_options()) << options_help(output_options());
            return 0;
        }
        ParamValues in_values = default_values(input_options());
        ParamValues out_values = default_values(output_options());
        std::array<OptionGroup, 2> groups{{{"", input_options(), &in_values},
                                           {"", output_options(), &out_values}}};
        auto positional = parse_args(args, groups);
        expect_positional(program, positional, 2, "IN OUT [--resolution c] [--binary]");
        const WriteOptions out_options = write_options(out_values, Range::hdr);
        check_output(positional[1], out_options, out_values, positional[0]);
        LoadedImage in = load(positional[0], read_options(in_values), program);
        save(positional[1], in.image, out_options, out_values, positional[0], program);
        return 0;
    });
}

int run_scene(std::span<char* const> args) {
    constexpr std::string_view program = "hdrtone scene";
    return guarded(program, [&] {
        if (wants_help(args)) {
            std::cout << "usage: hdrtone scene OUT [options]\n\nWrites the bundled sample: a room lit by "
                         "a lamp, a window with dark mullions,\nand a sky with a sun about 10^4 times "
                         "brighter than the interior.\n\noptions:\n"
                      << options_help(scene_specs) << options_help(output_options());
            return 0;
        }
        ParamValues scene_values = default_values(scene_specs);
        ParamValues out_values = default_values(output_options());
        std::array<OptionGroup, 2> groups{{{"", scene_specs, &scene_values},
                                           {"", output_options(), &out_values}}};
        auto positional = parse_args(args, groups);
        expect_positional(program, positional, 1, "OUT [--width W] [--height H]");
        const WriteOptions out_options = write_options(out_values, Range::hdr);
        Image img = make_sample_scene(static_cast<int>(scene_values.number("width")),
                                      static_cast<int>(scene_values.number("height")));
        save(positional[0], img, out_options, out_values, "", program);
        return 0;
    });
}

}  // namespace hdrtone::cli
