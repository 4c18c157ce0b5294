// SPDX-License-Identifier: MIT
// hdrtone convert IN OUT: rewrite an image in another format, keeping its HDR values; and
// hdrtone scene OUT: write the bundled sample scene.

#include <array>
#include <charconv>
#include <iostream>

#include "cli/args.hpp"
#include "cli/batch.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/help.hpp"
#include "cli/preset.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/scene.hpp"
#include "hdrtone/stream.hpp"

namespace hdrtone::cli {

namespace {

constexpr std::array<ParamSpec, 2> scene_specs{{
    {.name = "width", .type = ParamType::integer, .help = "image width", .unit = "pixels",
     .default_value = 640, .min = 1, .max = 65536},
    {.name = "height", .type = ParamType::integer, .help = "image height", .unit = "pixels",
     .default_value = 400, .min = 1, .max = 65536},
}};

// One input to one output, for `convert IN OUT` and each file of a batch, in bands of rows when
// both formats stream (the same values and bytes); returns the pixels.
std::uint64_t convert_file(const std::string& in_path, const std::string& out_path, const ReadOptions& read,
                           const WriteOptions& out_options, const ParamValues& out_values) {
    constexpr std::string_view program = "hdrtone convert";
    if (in_path != "-" && out_path != "-") {  // standard input and output go through memory
        check_output(out_path, out_options, out_values, in_path);
        std::optional<StreamResult> done;
        try {
            done = convert_file(in_path, out_path, read, out_options);
        } catch (const std::bad_alloc&) {
            throw Error(in_path, "out of memory while streaming (see --max-memory)");
        }
        if (done) {
            for (const std::string& w : done->read_warnings) warn(program, w);
            for (const std::string& w : done->write.warnings) warn(program, quote_name(out_path) + ": " + w);
            return static_cast<std::uint64_t>(done->width) * static_cast<std::uint64_t>(done->height);
        }
    }
    LoadedImage in = load(in_path, read, program);
    save(out_path, in.image, out_options, out_values, in_path, program);
    return in.image.pixel_count();
}

}  // namespace

int run_convert(std::span<char* const> args) {
    constexpr std::string_view program = "hdrtone convert";
    return guarded(program, [&] {
        if (wants_help(args)) {
            std::cout << "usage: hdrtone convert IN OUT [options]\n       hdrtone convert IN... --out-dir DIR --format F "
                         "[options]\n\nRewrites IN in the format of OUT's "
                         "extension, keeping the HDR values\n(HDR PPM: #MAX= and colour resolution c).\n\n"
                         "options:\n"
                      << options_help(input_options()) << options_help(output_options())
                      << options_help(batch_options()) << options_help(preset_options()) << batch_help()
                      << "\nconvert's batch form needs --format: converting is choosing the format.\n";
            return 0;
        }
        ParamValues in_values = default_values(input_options());
        ParamValues out_values = default_values(output_options());
        ParamValues extra;
        std::array<OptionGroup, 2> groups{{{"", input_options(), &in_values},
                                           {"", output_options(), &out_values}}};
        auto positional = parse_command_line(args, groups, extra);
        const std::string& preset_path = extra.text("save-preset");
        const std::string preset = preset_path.empty() ? std::string() : preset_text("hdrtone convert options", groups);
        if (write_preset_only(positional, extra, out_values.flag("force"), preset)) return 0;
        const WriteOptions out_options = write_options(out_values, Range::hdr);
        if (!extra.text("out-dir").empty()) {
            // No default format: converting is choosing one, and a default such as the input's
            // own would write files beside the inputs that only differ by folder.
            if (out_options.format.empty()) throw UsageError("--out-dir needs --format (the format to convert to)");
            const ReadOptions read = read_options(in_values);
            return run_batch_command(program, positional, extra, format_extension(out_options.format),
                                     out_values.flag("force"), read.max_memory, preset,
                                     [&](const BatchJob& job, std::uint64_t memory_limit) {
                                         ReadOptions r = read;
                                         r.max_memory = memory_limit;
                                         return convert_file(job.input, job.output, r, out_options, out_values);
                                     });
        }
        expect_positional(program, positional, 2, "IN OUT [--resolution c] [--binary]");
        check_output(positional[1], out_options, out_values, positional[0]);
        std::vector<std::string> inputs{positional[0]}, outputs{positional[1]};
        add_preset_files(extra, inputs, outputs);
        check_outputs(inputs, outputs, out_values.flag("force"));
        if (!preset_path.empty()) write_text_file(preset_path, preset);
        convert_file(positional[0], positional[1], read_options(in_values), out_options, out_values);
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
