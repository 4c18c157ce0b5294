// SPDX-License-Identifier: MIT
// hdrtone: the umbrella tool, every operator and utility as a command.
#include "cli/commands.hpp"

int main(int argc, char** argv) { return hdrtone::cli::hdrtone_main(argc, argv); }
