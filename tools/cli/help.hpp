// SPDX-License-Identifier: MIT
#pragma once
// Help texts, generated from the registry and the commands' option lists.

#include <span>
#include <string>
#include <string_view>

#include "hdrtone/registry.hpp"

namespace hdrtone::cli {

std::string version_text();
std::string operator_help(const OperatorSpec& op, std::string_view program);
std::string options_help(std::span<const ParamSpec> options);
std::string main_help();

}  // namespace hdrtone::cli
