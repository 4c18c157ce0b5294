// SPDX-License-Identifier: MIT
#pragma once
// `hdrtone OP FRAME... --out-dir DIR --sequence [--fps F] [--adapt-seconds S]`: the inputs are
// the frames of an animation, in order; the global statistics the operator uses are smoothed
// over time (hdrtone/sequence.hpp), so a light switching on does not make the picture jump.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "hdrtone/io.hpp"
#include "hdrtone/registry.hpp"

namespace hdrtone::cli {

// --sequence, --fps, --adapt-seconds.
std::span<const ParamSpec> sequence_options();

// The sequence form once the options are parsed (`values` holds the operator's and the
// sequence's, `extra` the batch's): the frames run one after another in input order through
// one SequenceToneMapper, each written to DIR/<stem>.<ext> as the batch form names them. An
// operator without statistics to smooth with these values (local ones) is a usage error.
int run_sequence(const OperatorSpec& op, std::string_view program, std::span<const std::string> frames,
                 const ParamValues& values, const ParamValues& extra, const ReadOptions& read,
                 const WriteOptions& out_options, std::string_view extension, const std::string& preset);

}  // namespace hdrtone::cli
