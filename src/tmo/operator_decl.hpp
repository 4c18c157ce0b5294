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

}  // namespace decl

template <typename P, typename Run>
OperatorSpec typed_operator(OperatorSpec spec, Run) {
    spec.apply = &decl::typed_apply<P, Run>;
    return spec;
}

}  // namespace hdrtone
