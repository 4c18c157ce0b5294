// SPDX-License-Identifier: MIT
// The command table and the dispatch of the umbrella tool: hdrtone <command|operator> ...

#include <array>
#include <iostream>
#include <string>

#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/help.hpp"

namespace hdrtone::cli {

namespace {

const std::array command_table{
    Command{"convert", "IN OUT | IN... --out-dir DIR --format F [options]", "convert, keeping the HDR values", run_convert},
    Command{"info", "IN [options]", "size, format, header fields, statistics", run_info},
    Command{"scene", "OUT [--width W] [--height H]", "write the bundled sample HDR scene", run_scene},
    Command{"score", "HDR LDR [--map FILE] [--verbose]", "TMQI quality (Q, S, N) of an 8-bit tone-mapped image", run_score},
    Command{"rank", "HDR [--ops a,b,...] [--out-dir DIR]", "score every operator's result, sorted by Q", run_rank},
    Command{"sheet", "IN OUT [--ops a,b,...] [--columns N] [--width W]", "every operator's result on one labelled contact sheet, with TMQI", run_sheet},
    Command{"list", "[--names]", "every operator with its parameters", run_list},
    Command{"help", "[operator|command]", "help on one operator or command", run_help},
    Command{"version", "", "the version", run_version},
    Command{"view", "IN OUT.html [--compare IN2] [--title T]", "a self-contained HTML viewer (WebGL2) of an HDR image", run_view},
    Command{"tile", "IN OUT --width W --height H", "tile an image (benchmarks)", run_tile, false},
};

}  // namespace

std::span<const Command> commands() { return command_table; }

const Command* find_command(std::string_view name) {
    for (const Command& c : command_table)
        if (c.name == name) return &c;
    return nullptr;
}

int run_version(std::span<char* const>) {
    std::cout << version_text() << '\n';
    return 0;
}

int hdrtone_main(int argc, char** argv) {
    install_cleanup_handlers();
    std::span<char* const> all(argv + 1, argc - 1);
    if (all.empty()) {
        std::cerr << main_help();
        return 2;
    }
    std::string_view name = all[0];
    const std::span<char* const> args = all.subspan(1);
    if (name == "--version") name = "version";
    if (name == "--help" || name == "-h") name = "help";
    if (const Command* command = find_command(name)) return command->run(args);
    if (const OperatorSpec* op = find_operator(name)) return run_operator(*op, "hdrtone " + std::string(name), args);
    std::cerr << "hdrtone: unknown command or operator \"" << name << "\" (see hdrtone help)\n";
    return 2;
}

}  // namespace hdrtone::cli
