// SPDX-License-Identifier: MIT
// The list of every operator, in the order `hdrtone list` shows them, and the one entry point
// that runs an operator.

#include <array>

#include "hdrtone/registry.hpp"
#include "tmo/specs.hpp"

namespace hdrtone {

namespace {

const std::array<const OperatorSpec*, 6> all{
    &specs::clamp, &specs::equalize, &specs::equalize_clamp, &specs::gamma, &specs::clamp_gamma,
    &specs::mantiuk08,
};

}  // namespace

std::span<const OperatorSpec* const> operators() { return all; }

const OperatorSpec* find_operator(std::string_view name) {
    for (const OperatorSpec* op : all)
        if (op->name == name) return op;
    return nullptr;
}

Image tone_map(const OperatorSpec& op, const Image& image, const ParamValues& values) {
    return op.apply(image, values);
}

}  // namespace hdrtone
