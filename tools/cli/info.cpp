// SPDX-License-Identifier: MIT
// hdrtone info IN: size, format and header fields as read, statistics.

#include <array>
#include <cstdio>
#include <iostream>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/help.hpp"
#include "hdrtone/stats.hpp"

namespace hdrtone::cli {

namespace {

std::string num(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

}  // namespace

int run_info(std::span<char* const> args) {
    constexpr std::string_view program = "hdrtone info";
    return guarded(program, [&] {
        if (wants_help(args)) {
            std::cout << "usage: hdrtone info IN [options]\n\nPrints the size, the format and its header "
                         "fields as read, per-channel statistics,\nthe log-average luminance, the dynamic "
                         "range and counts of zero, negative and\nnon-finite values.\n\noptions:\n"
                      << options_help(input_options());
            return 0;
        }
        ParamValues in_values = default_values(input_options());
        std::array<OptionGroup, 1> groups{{{"", input_options(), &in_values}}};
        auto positional = parse_args(args, groups);
        expect_positional(program, positional, 1, "IN");
        LoadedImage in = load(positional[0], read_options(in_values), program);
        const Image& img = in.image;
        const ImageStats s = compute_stats(img);
        std::cout << "file: " << quote_name(positional[0]) << '\n'
                  << "size: " << img.width() << " x " << img.height() << " (" << img.pixel_count()
                  << " pixels)\n"
                  << "format: " << in.info.format << '\n';
        for (const auto& [key, value] : in.info.fields) std::cout << "  " << key << ": " << value << '\n';
        std::cout << "channel        min            max            mean\n";
        for (int c = 0; c < 3; ++c) {
            char line[120];
            std::snprintf(line, sizeof line, "  %c      %-14s %-14s %s\n", "RGB"[c], num(s.channels[c].min).c_str(),
                          num(s.channels[c].max).c_str(), num(s.channels[c].mean).c_str());
            std::cout << line;
        }
        std::cout << "luminance: min " << num(s.min_luminance) << ", max " << num(s.max_luminance)
                  << ", smallest positive " << num(s.min_positive_luminance) << '\n'
                  << "log-average luminance: " << num(s.log_average_luminance) << '\n'
                  << "dynamic range: " << num(s.dynamic_range_stops) << " stops ("
                  << num(s.dynamic_range_decades) << " decades), max / smallest positive luminance\n"
                  << "values: " << s.zero_values << " zero, " << s.negative_values << " negative, "
                  << s.nonfinite_values << " non-finite\n";
        return 0;
    });
}

}  // namespace hdrtone::cli
