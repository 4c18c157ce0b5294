// SPDX-License-Identifier: MIT
// The list of every operator, in the order `hdrtone list` shows them, and the one entry point
// that runs an operator (tone_map, in pipeline.cpp).

#include <array>

#include "hdrtone/registry.hpp"
#include "tmo/specs.hpp"

namespace hdrtone {

namespace {

const std::array all{
    &specs::clamp, &specs::equalize, &specs::equalize_clamp, &specs::gamma, &specs::clamp_gamma,
    &specs::reinhard02, &specs::drago03, &specs::reinhard05,
    &specs::aces, &specs::aces_hill, &specs::hable, &specs::agx, &specs::pbr_neutral, &specs::lottes,
    &specs::reinhard_extended, &specs::mantiuk08, &specs::fattal02,
    &specs::ferradans11,
};

}  // namespace

std::span<const OperatorSpec* const> operators() { return all; }

const OperatorSpec* find_operator(std::string_view name) {
    for (const OperatorSpec* op : all)
        if (op->name == name) return op;
    return nullptr;
}

}  // namespace hdrtone
