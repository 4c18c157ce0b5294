// SPDX-License-Identifier: MIT
#pragma once
// Registry entries from typed declarations: an operator's parameters are param<&P::member>()
// specs (src/core/param_decl.hpp) and its entry names the struct P and the function that runs
// it; the adapter from parsed values to P is generated here, once for every operator.
//
//   const OperatorSpec drago03 = typed_operator<tmo::Drago03Params>({.name = "drago03", ...,
//       .params = drago03_params}, [](Image img, const tmo::Drago03Params& p) {
//           return tmo::drago03(std::move(img), p); });
//
// The function may also take a ToneMapReport& third, to return what it found besides the image.

#include <any>
#include <memory>
#include <optional>
#include <type_traits>
#include <utility>

#include "core/param_decl.hpp"
#include "hdrtone/registry.hpp"

namespace hdrtone {

// For operators without parameters.
struct NoParams {};

namespace decl {

template <typename P, typename Run>
Image typed_apply(Image image, const ParamValues& values, std::span<const ParamSpec> params,
                  ToneMapReport& report) {
    static_assert(std::is_empty_v<Run>, "the run function is a captureless lambda");
    const P p = typed_params<P>(params, values);
    if constexpr (std::is_invocable_v<Run, Image, const P&, ToneMapReport&>) {
        return Run{}(std::move(image), p, report);
    } else {
        return Run{}(std::move(image), p);
    }
}

template <typename P, typename Gather>
std::unique_ptr<StatsGatherer> typed_gather(const ParamValues& values, std::span<const ParamSpec> params,
                                            int width, int height) {
    static_assert(std::is_empty_v<Gather>, "the gather function is a captureless lambda");
    return Gather{}(typed_params<P>(params, values), width, height);
}

template <typename P, typename Map>
std::unique_ptr<RowMapper> typed_mapper(std::span<const double> stats, const ParamValues& values,
                                        std::span<const ParamSpec> params) {
    static_assert(std::is_empty_v<Map>, "the map function is a captureless lambda");
    return Map{}(stats, typed_params<P>(params, values));
}

template <typename P, typename State, typename Frame>
Image typed_frame(Image image, const ParamValues& values, std::span<const ParamSpec> params, std::any& state,
                  double seconds) {
    static_assert(std::is_empty_v<Frame>, "the frame function is a captureless lambda");
    if (!state.has_value()) state = std::optional<State>{};
    return Frame{}(std::move(image), typed_params<P>(params, values), std::any_cast<std::optional<State>&>(state),
                   seconds);
}

template <typename F>
class FunctionMapper final : public RowMapper {
public:
    explicit FunctionMapper(F f) : f_(std::move(f)) {}
    void map_rows(Image& band) const override { f_(band); }

private:
    F f_;
};

}  // namespace decl

template <typename P, typename Run>
OperatorSpec typed_operator(OperatorSpec spec, Run) {
    spec.apply = &decl::typed_apply<P, Run>;
    return spec;
}

// A global operator's split (registry.hpp, StatsGatherer): `gather(const P&, width, height)`
// returns its StatsGatherer (null: these parameters need the whole image), `map(stats, const
// P&)` its RowMapper; both captureless lambdas. `spec.stats` names the numbers.
//
//   typed_split<tmo::Drago03Params>(typed_operator<...>(...),
//       [](const tmo::Drago03Params&, int w, int h) { return tmo::drago03_gatherer(w, h); },
//       [](std::span<const double> s, const tmo::Drago03Params& p) { return tmo::drago03_mapper(s, p); });
template <typename P, typename Gather, typename Map>
OperatorSpec typed_split(OperatorSpec spec, Gather, Map) {
    spec.gather = &decl::typed_gather<P, Gather>;
    spec.mapper = &decl::typed_mapper<P, Map>;
    return spec;
}

// An operator's own time-dependent model (OperatorSpec::apply_frame): `frame(Image, const P&,
// std::optional<State>& state, double seconds)`, a captureless lambda; the sequence keeps the
// std::optional<State> (empty before the first frame) in its std::any.
template <typename P, typename State, typename Frame>
OperatorSpec typed_temporal(OperatorSpec spec, Frame) {
    spec.apply_frame = &decl::typed_frame<P, State, Frame>;
    return spec;
}

// A RowMapper calling f(Image& band).
template <typename F>
std::unique_ptr<RowMapper> row_mapper(F f) {
    return std::make_unique<decl::FunctionMapper<F>>(std::move(f));
}

}  // namespace hdrtone
