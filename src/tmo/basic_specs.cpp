// SPDX-License-Identifier: MIT
// Registry entries of the assignment's five operators. Defaults come from the parameter
// structs, so they are written once.

#include <array>
#include <utility>

#include "hdrtone/tmo/basic.hpp"
#include "tmo/spec_helpers.hpp"
#include "tmo/specs.hpp"

namespace hdrtone::specs {

namespace {

using tmo::ClampGammaParams, tmo::EqualizeClampParams, tmo::EqualizeParams, tmo::GammaParams;

constexpr std::string_view assignment = "the assignment's section 2 (docs: assignment-es.txt)";

constexpr ParamSpec value_spec{
    .name = "value",
    .help = "clamping value V: values above V become 1",
    .min = 0,
    .min_exclusive = true,
};
constexpr ParamSpec gamma_spec{
    .name = "gamma",
    .help = "gamma G of the curve v^(1/G); G > 1 brightens",
    .min = 0,
    .min_exclusive = true,
};
constexpr std::array equalize_params{param<&EqualizeParams::from_min>({
    .name = "from-min",
    .help = "map [min, max] onto [0, 1] instead of [0, max]",
})};
constexpr std::array equalize_clamp_params{param<&EqualizeClampParams::value>(value_spec)};
constexpr std::array gamma_params{param<&GammaParams::gamma>(gamma_spec)};
constexpr std::array<StatSpec, 2> value_range_stats{{
    {.name = "max", .help = "the largest finite channel value", .luminance = true},
    {.name = "min", .help = "the smallest finite channel value", .luminance = true},
}};
constexpr std::array clamp_gamma_params{param<&ClampGammaParams::value>(value_spec),
                                        param<&ClampGammaParams::gamma>(gamma_spec)};

}  // namespace

const OperatorSpec clamp = typed_operator<NoParams>({
    .name = "clamp",
    .summary = "clamp every value above 1",
    .description = "v' = min(v, 1), per channel. Keeps the values of [0, 1] as they are and burns "
                   "everything brighter to white.",
    .reference = assignment,
    .output = OutputKind::display_encoded,
    .scope = Scope::pointwise,
}, [](Image img, const NoParams&) { return tmo::clamp(std::move(img)); });

const OperatorSpec equalize = typed_split<EqualizeParams>(typed_operator<EqualizeParams>({
    .name = "equalize",
    .summary = "linear map of [0, max] onto [0, 1] (normalisation)",
    .description = "v' = v / max, per channel, where max is the largest channel value of the image "
                   "(with --from-min: v' = (v - min) / (max - min)).",
    .reference = assignment,
    .output = OutputKind::display_encoded,
    .scope = Scope::global,
    .params = equalize_params,
    .stats = value_range_stats,
}, [](Image img, const EqualizeParams& p) { return tmo::equalize(std::move(img), p); }),
    [](const EqualizeParams&, int, int) { return tmo::value_range_gatherer(); },
    [](std::span<const double> s, const EqualizeParams& p) { return tmo::equalize_mapper(s, p); });

const OperatorSpec equalize_clamp = typed_operator<EqualizeClampParams>({
    .name = "equalize-clamp",
    .summary = "clamp at V, then map [0, V] onto [0, 1]",
    .description = "v' = min(v, V) / V, per channel. V = 1 gives clamp, V = max gives equalize.",
    .reference = assignment,
    .output = OutputKind::display_encoded,
    .scope = Scope::pointwise,
    .params = equalize_clamp_params,
}, [](Image img, const EqualizeClampParams& p) { return tmo::equalize_clamp(std::move(img), p); });

const OperatorSpec gamma = typed_split<GammaParams>(typed_operator<GammaParams>({
    .name = "gamma",
    .summary = "equalize, then a gamma curve",
    .description = "v' = (v / max)^(1/G), per channel, where max is the largest channel value.",
    .reference = assignment,
    .output = OutputKind::display_encoded,
    .scope = Scope::global,
    .params = gamma_params,
    .stats = value_range_stats,  // min unused
}, [](Image img, const GammaParams& p) { return tmo::gamma(std::move(img), p); }),
    [](const GammaParams&, int, int) { return tmo::value_range_gatherer(); },
    [](std::span<const double> s, const GammaParams& p) { return tmo::gamma_mapper(s, p); });

const OperatorSpec clamp_gamma = typed_operator<ClampGammaParams>({
    .name = "clamp-gamma",
    .summary = "clamp at V, equalize [0, V], then a gamma curve",
    .description = "v' = (min(v, V) / V)^(1/G), per channel. Every other basic operator is a special "
                   "case of this one.",
    .reference = assignment,
    .output = OutputKind::display_encoded,
    .scope = Scope::pointwise,
    .params = clamp_gamma_params,
}, [](Image img, const ClampGammaParams& p) { return tmo::clamp_gamma(std::move(img), p); });

}  // namespace hdrtone::specs
