// SPDX-License-Identifier: MIT
// hdrtone tile IN OUT --width W --height H: a hidden command for the benchmarks. It repeats IN,
// mirrored at every seam (so the big image has no hard edges a local operator would react
// to), until it covers W x H pixels, and writes it with the HDR range of OUT's format.

#include <array>
#include <iostream>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/help.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone::cli {

namespace {

constexpr std::array<ParamSpec, 2> tile_specs{{
    {.name = "width", .type = ParamType::integer, .help = "output width", .unit = "pixels",
     .default_value = 4096, .min = 1, .max = 1 << 20},
    {.name = "height", .type = ParamType::integer, .help = "output height", .unit = "pixels",
     .default_value = 2048, .min = 1, .max = 1 << 20},
}};

// Index into [0, n) of position i of the mirrored repetition: 0 1 .. n-1 n-1 .. 1 0 0 1 ..
int mirrored(long i, int n) {
    const long period = 2L * n;
    const long m = i % period;
    return static_cast<int>(m < n ? m : period - 1 - m);
}

}  // namespace

int run_tile(std::span<char* const> args) {
    constexpr std::string_view program = "hdrtone tile";
    return guarded(program, [&] {
        if (wants_help(args)) {
            std::cout << "usage: hdrtone tile IN OUT --width W --height H\n\nRepeats IN, mirrored at "
                         "the seams, to W x H pixels (for benchmarks).\n\noptions:\n"
                      << options_help(tile_specs) << options_help(input_options())
                      << options_help(output_options());
            return 0;
        }
        ParamValues tile_values = default_values(tile_specs);
        ParamValues in_values = default_values(input_options());
        ParamValues out_values = default_values(output_options());
        std::array<OptionGroup, 3> groups{{{"", tile_specs, &tile_values},
                                           {"", input_options(), &in_values},
                                           {"", output_options(), &out_values}}};
        auto positional = parse_args(args, groups);
        expect_positional(program, positional, 2, "IN OUT --width W --height H");
        const WriteOptions out_options = write_options(out_values, Range::hdr);
        check_output(positional[1], out_options, out_values, positional[0]);
        const LoadedImage in = load(positional[0], read_options(in_values), program);
        const int w = static_cast<int>(tile_values.number("width"));
        const int h = static_cast<int>(tile_values.number("height"));
        const Image& src = in.image;
        Image out(w, h);
        parallel_for_rows(h, w, [&](const RowChunk& c) {
            for (int y = c.y0; y < c.y1; ++y) {
                const float* s = src.row(mirrored(y, src.height())).data();
                float* d = out.row(y).data();
                for (int x = 0; x < w; ++x) {
                    const float* p = s + 3 * mirrored(x, src.width());
                    d[3 * x] = p[0], d[3 * x + 1] = p[1], d[3 * x + 2] = p[2];
                }
            }
        });
        save(positional[1], out, out_options, out_values, positional[0], program);
        return 0;
    });
}

}  // namespace hdrtone::cli
