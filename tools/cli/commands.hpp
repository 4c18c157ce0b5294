// SPDX-License-Identifier: MIT
#pragma once
// The commands of the hdrtone tools, in one table read by the dispatch and the help. Each
// returns the process exit status: 0 success, 1 a file or runtime error, 2 a usage error.

#include <span>
#include <string_view>

#include "hdrtone/registry.hpp"

namespace hdrtone::cli {

struct Command {
    std::string_view name;
    std::string_view usage;    // the arguments after the name: "IN OUT [options]"
    std::string_view summary;  // one line, for `hdrtone help`
    int (*run)(std::span<char* const> args);
    bool listed = true;  // false: hidden from the help (benchmark helpers)
};

// Every command, in the order the help lists them (operators are dispatched separately).
std::span<const Command> commands();
const Command* find_command(std::string_view name);

int hdrtone_main(int argc, char** argv);
int operator_main(std::string_view op_name, int argc, char** argv);

// `program` is what messages and help call the tool ("hdrtone clamp", "hdrtone-clamp").
int run_operator(const OperatorSpec& op, std::string_view program, std::span<char* const> args);
int run_list(std::span<char* const> args);
int run_help(std::span<char* const> args);
int run_info(std::span<char* const> args);
int run_convert(std::span<char* const> args);
int run_scene(std::span<char* const> args);
int run_score(std::span<char* const> args);
int run_rank(std::span<char* const> args);
int run_sheet(std::span<char* const> args);
int run_version(std::span<char* const> args);
int run_view(std::span<char* const> args);
// Hidden (not in help): tiles an image to a given size, for the benchmarks.
int run_tile(std::span<char* const> args);

}  // namespace hdrtone::cli
