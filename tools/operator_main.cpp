// SPDX-License-Identifier: MIT
// hdrtone-<operator>: one operator as an independent application.
#include "cli/commands.hpp"

int main(int argc, char** argv) {
    return hdrtone::cli::operator_main(HDRTONE_OPERATOR, argc, argv);
}
