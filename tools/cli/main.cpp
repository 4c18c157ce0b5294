// SPDX-License-Identifier: MIT
// Dispatch of the umbrella tool: hdrtone <command|operator> ...

#include <iostream>
#include <string>

#include "cli/commands.hpp"
#include "cli/help.hpp"

namespace hdrtone::cli {

int hdrtone_main(int argc, char** argv) {
    std::span<char* const> all(argv + 1, argc - 1);
    if (all.empty()) {
        std::cerr << main_help();
        return 2;
    }
    std::string_view command = all[0];
    std::span<char* const> args = all.subspan(1);
    if (command == "--version" || command == "version") {
        std::cout << version_text() << '\n';
        return 0;
    }
    if (command == "--help" || command == "-h" || command == "help") return run_help(args);
    if (command == "list") return run_list(args);
    if (command == "info") return run_info(args);
    if (command == "convert") return run_convert(args);
    if (command == "scene") return run_scene(args);
    if (command == "tile") return run_tile(args);
    if (const OperatorSpec* op = find_operator(command)) {
        return run_operator(*op, "hdrtone " + std::string(command), args);
    }
    std::cerr << "hdrtone: unknown command or operator \"" << command << "\" (see hdrtone help)\n";
    return 2;
}

}  // namespace hdrtone::cli
