// SPDX-License-Identifier: MIT
#pragma once
// Command-line parsing: positional arguments and `--name value` / `--name=value` options,
// looked up in the ParamSpec lists of the operator and of the command. Booleans take no value.

#include <span>
#include <string>
#include <vector>

#include "hdrtone/registry.hpp"

namespace hdrtone::cli {

struct OptionGroup {
    std::string_view owner;  // what errors name before the option; "" when the caller prefixes
    std::span<const ParamSpec> specs;
    ParamValues* values;
};

// Fills the groups' values from args; returns the positional arguments. "--" ends options; "-"
// is positional (stdin or stdout). Throws UsageError.
// Messages do not name the command: the caller's error handler prefixes it.
std::vector<std::string> parse_args(std::span<char* const> args, std::span<OptionGroup> groups);

// True when args contain --help or -h before "--".
bool wants_help(std::span<char* const> args);

}  // namespace hdrtone::cli
