// SPDX-License-Identifier: MIT
#pragma once
// `hdrtone OP --auto`: chooses the operator's tunable parameters (OperatorSpec::tunables) by
// maximising TMQI Q of its 8-bit result on a ~0.5 Mpx proxy of the input (tune_tmqi).

#include <string_view>

#include "hdrtone/image.hpp"
#include "hdrtone/registry.hpp"

namespace hdrtone::cli {

// Returns `values` with the chosen tunables set, through set_param from the same text it prints
// to stderr as a command-line fragment ("--key 0.2134 --white 12.3"), so a run with that
// fragment instead of --auto writes the same bytes. Parameters set on the command line (their
// text is not empty) are not tuned. Candidates are rounded to 4 significant digits. The start
// point is the run without --auto; an automatic default (reinhard02 --white, reinhard05
// --contrast) starts the search from the value its rule gives on the proxy, but the start point
// itself is rendered with the automatic rule, and when no candidate beats it the automatic rule
// is kept (the fragment then leaves that parameter out). The choice is then checked on the full
// image: when its TMQI Q there is below the start point's, the start point is kept (measured:
// reinhard05 on mpi_atrium_3 lost 0.07 in Q at full size while gaining on the proxy).
ParamValues auto_tune(const OperatorSpec& op, const Image& image, const ParamValues& values,
                      std::string_view program);

}  // namespace hdrtone::cli
