// SPDX-License-Identifier: MIT
// The list of every operator (operators.def), in the order `hdrtone list` shows them.

#include <array>

#include "hdrtone/registry.hpp"
#include "tmo/specs.hpp"

namespace hdrtone {

namespace {

const std::array all{
#define HDRTONE_OPERATOR(id, name) &specs::id,
#include "tmo/operators.def"
#undef HDRTONE_OPERATOR
};

}  // namespace

std::span<const OperatorSpec* const> operators() { return all; }

const OperatorSpec* find_operator(std::string_view name) {
    for (const OperatorSpec* op : all)
        if (op->name == name) return op;
    return nullptr;
}

Scope scope_of(const OperatorSpec& op, const ParamValues& values) {
    if (!op.local_switch.empty() && values.flag(op.local_switch)) return Scope::local;
    return op.scope;
}

std::string_view scope_name(Scope scope) {
    switch (scope) {
        case Scope::pointwise: return "pointwise";
        case Scope::global: return "global";
        case Scope::local: return "local";
    }
    return "?";
}

}  // namespace hdrtone
