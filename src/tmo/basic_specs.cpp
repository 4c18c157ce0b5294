// SPDX-License-Identifier: MIT
// Registry entries of the assignment's five operators. Defaults come from the parameter
// structs, so they are written once.

#include <array>
#include <utility>

#include "hdrtone/tmo/basic.hpp"
#include "tmo/specs.hpp"

namespace hdrtone::specs {

namespace {

constexpr std::string_view assignment = "the assignment, section 2 (../shared/docs/assignment-es.txt)";

constexpr ParamSpec value_param{
    .name = "value",
    .help = "clamping value V: values above V become 1",
    .default_value = tmo::ClampGammaParams{}.value,
    .min = 0,
    .min_exclusive = true,
};
constexpr ParamSpec gamma_param{
    .name = "gamma",
    .help = "gamma G of the curve v^(1/G); G > 1 brightens",
    .default_value = tmo::ClampGammaParams{}.gamma,
    .min = 0,
    .min_exclusive = true,
};
constexpr std::array<ParamSpec, 1> equalize_params{{{
    .name = "from-min",
    .type = ParamType::flag,
    .help = "map [min, max] onto [0, 1] instead of [0, max]",
}}};
constexpr std::array<ParamSpec, 1> equalize_clamp_params{value_param};
constexpr std::array<ParamSpec, 1> gamma_params{gamma_param};
constexpr std::array<ParamSpec, 2> clamp_gamma_params{value_param, gamma_param};

float real(const ParamValues& v, std::string_view name) { return static_cast<float>(v.number(name)); }

}  // namespace

const OperatorSpec clamp{
    .name = "clamp",
    .summary = "clamp every value above 1",
    .description = "v' = min(v, 1), per channel. Keeps the values of [0, 1] as they are and burns "
                   "everything brighter to white.",
    .reference = assignment,
    .output = OutputKind::display_encoded,
    .apply = [](Image img, const ParamValues&) { return tmo::clamp(std::move(img)); },
};

const OperatorSpec equalize{
    .name = "equalize",
    .summary = "linear map of [0, max] onto [0, 1] (normalisation)",
    .description = "v' = v / max, per channel, where max is the largest channel value of the image "
                   "(with --from-min: v' = (v - min) / (max - min)).",
    .reference = assignment,
    .output = OutputKind::display_encoded,
    .params = equalize_params,
    .apply = [](Image img, const ParamValues& v) {
        return tmo::equalize(std::move(img), {.from_min = v.flag("from-min")});
    },
};

const OperatorSpec equalize_clamp{
    .name = "equalize-clamp",
    .summary = "clamp at V, then map [0, V] onto [0, 1]",
    .description = "v' = min(v, V) / V, per channel. V = 1 gives clamp, V = max gives equalize.",
    .reference = assignment,
    .output = OutputKind::display_encoded,
    .params = equalize_clamp_params,
    .apply = [](Image img, const ParamValues& v) {
        return tmo::equalize_clamp(std::move(img), {.value = real(v, "value")});
    },
};

const OperatorSpec gamma{
    .name = "gamma",
    .summary = "equalize, then a gamma curve",
    .description = "v' = (v / max)^(1/G), per channel, where max is the largest channel value.",
    .reference = assignment,
    .output = OutputKind::display_encoded,
    .params = gamma_params,
    .apply = [](Image img, const ParamValues& v) {
        return tmo::gamma(std::move(img), {.gamma = real(v, "gamma")});
    },
};

const OperatorSpec clamp_gamma{
    .name = "clamp-gamma",
    .summary = "clamp at V, equalize [0, V], then a gamma curve",
    .description = "v' = (min(v, V) / V)^(1/G), per channel. Every other basic operator is a special "
                   "case of this one.",
    .reference = assignment,
    .output = OutputKind::display_encoded,
    .params = clamp_gamma_params,
    .apply = [](Image img, const ParamValues& v) {
        return tmo::clamp_gamma(std::move(img), {.value = real(v, "value"), .gamma = real(v, "gamma")});
    },
};

}  // namespace hdrtone::specs
