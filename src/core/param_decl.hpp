// SPDX-License-Identifier: MIT
#pragma once
// Typed parameter declarations: a ParamSpec bound to a member of a parameter struct, with its
// default read from the struct's own initialiser and its type deduced from the member's. The
// adapter from parsed values (ParamValues, filled by the command line) to the struct is
// generated from the same declaration, so a parameter is spelled once and a misspelt member
// does not compile:
//
//   constexpr std::array params{
//       param<&tmo::Drago03Params::bias>({.name = "bias", .help = "...", .min = 0, .max = 1}),
//       saturation_param<&tmo::Drago03Params::color>(),
//   };
//   const OperatorSpec drago03 = typed_operator<tmo::Drago03Params, tmo::drago03>({...}, params);
//
// Members may be nested (param<&Outer::inner, &Inner::value>). Member types: float, double,
// int, bool (a switch), an enum (a choice: ParamSpec::choices in the enum's order), and
// std::optional of a number (nullopt is "automatic": ParamSpec::auto_default says how).

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "hdrtone/registry.hpp"

namespace hdrtone {

namespace decl {

template <typename T>
struct member_traits;
template <typename C, typename T>
struct member_traits<T C::*> {
    using object = C;
    using value = T;
};

template <typename T>
struct is_optional : std::false_type {};
template <typename T>
struct is_optional<std::optional<T>> : std::true_type {};

// The struct a member path starts from, and the type it ends at.
template <auto First, auto... Rest>
struct root {
    using type = typename member_traits<decltype(First)>::object;
};
template <auto... Path>
struct leaf;
template <auto Last>
struct leaf<Last> {
    using type = typename member_traits<decltype(Last)>::value;
};
template <auto First, auto Second, auto... Rest>
struct leaf<First, Second, Rest...> : leaf<Second, Rest...> {};

template <auto First, auto... Rest>
constexpr auto& follow(auto& object) {
    if constexpr (sizeof...(Rest) == 0) {
        return object.*First;
    } else {
        return follow<Rest...>(object.*First);
    }
}

// One address per type, so the generated adapter can check that a spec belongs to its struct.
template <typename T>
inline constexpr char type_tag = 0;

template <typename V>
constexpr ParamType type_of() {
    if constexpr (is_optional<V>::value) {
        return type_of<typename V::value_type>();
    } else if constexpr (std::is_same_v<V, bool>) {
        return ParamType::flag;
    } else if constexpr (std::is_enum_v<V>) {
        return ParamType::choice;
    } else if constexpr (std::is_integral_v<V>) {
        return ParamType::integer;
    } else {
        static_assert(std::is_floating_point_v<V>, "parameter members are numbers, bools, enums or optional numbers");
        return ParamType::real;
    }
}

template <auto... Path>
void assign(void* params, const ParamValues& values, const ParamSpec& spec) {
    const std::string_view name = spec.name;
    using V = typename leaf<Path...>::type;
    auto& member = follow<Path...>(*static_cast<typename root<Path...>::type*>(params));
    if constexpr (is_optional<V>::value) {
        const std::optional<double> n = values.optional_number(name);
        if (n) {
            member = static_cast<typename V::value_type>(*n);
        } else {
            member.reset();
        }
    } else if constexpr (std::is_same_v<V, bool>) {
        member = values.flag(name);
    } else if constexpr (std::is_enum_v<V>) {
        const std::string& text = values.choice(name);
        std::size_t index = 0;
        while (index < spec.choices.size() && spec.choices[index] != text) ++index;
        if (index == spec.choices.size()) throw std::logic_error("--" + std::string(name) + ": not a choice: " + text);
        member = static_cast<V>(index);
    } else {
        member = static_cast<V>(values.number(name));
    }
}

}  // namespace decl

// `spec` with its type, default and adapter filled in from the member at Path.
template <auto... Path>
constexpr ParamSpec param(ParamSpec spec) {
    using Root = typename decl::root<Path...>::type;
    using V = typename decl::leaf<Path...>::type;
    const Root defaults{};
    const V& d = decl::follow<Path...>(defaults);
    spec.type = decl::type_of<V>();
    if constexpr (decl::is_optional<V>::value) {
        if (d.has_value()) {
            spec.default_value = static_cast<double>(*d);
        } else if (spec.auto_default.empty()) {
            throw std::logic_error("an automatic parameter needs auto_default");  // compile error in constexpr
        }
    } else if constexpr (std::is_enum_v<V>) {
        const auto index = static_cast<std::size_t>(d);
        if (index >= spec.choices.size()) throw std::logic_error("the default is not among the choices");
        spec.default_choice = spec.choices[index];
    } else if constexpr (!std::is_same_v<V, bool>) {
        spec.default_value = static_cast<double>(d);
    }
    spec.assign = &decl::assign<Path...>;
    spec.owner = &decl::type_tag<Root>;
    return spec;
}

// Fills a parameter struct from parsed values through the specs bound to its members (specs
// without a member, such as the pipeline's, are skipped).
template <typename P>
P typed_params(std::span<const ParamSpec> specs, const ParamValues& values) {
    P p{};
    for (const ParamSpec& s : specs) {
        if (!s.assign) continue;
        if (s.owner != &decl::type_tag<P>)
            throw std::logic_error("parameter --" + std::string(s.name) + " is bound to another struct");
        s.assign(&p, values, s);
    }
    return p;
}

}  // namespace hdrtone
