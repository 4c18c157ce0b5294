// SPDX-License-Identifier: MIT
#pragma once
// The operator registry: every tone mapping operator, its parameters (name, help, unit,
// default, range) and its output kind are declared once, here read by the command-line
// parser, the help, `hdrtone list`, the per-operator executables and the tests.

#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hdrtone/image.hpp"

namespace hdrtone {

// Whether an operator's result still needs a display transfer function (display_linear) or is
// already the value to put in the file (display_encoded).
enum class OutputKind { display_linear, display_encoded };

// text: any string, kept as given (a file name); read with ParamValues::text, "" when unset.
enum class ParamType { real, integer, flag, choice, text };

struct ParamSpec {
    std::string_view name;  // command-line name, without the leading "--"
    ParamType type = ParamType::real;
    std::string_view help;
    std::string_view unit;           // e.g. "EV", "pixels"; empty when unitless
    double default_value = 0;        // real, integer; flags default to off
    std::string_view auto_default;   // when not empty the default is computed from the image,
                                     // and this says how ("the largest luminance")
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    bool min_exclusive = false;
    bool max_exclusive = false;
    bool allow_infinity = false;  // also accept "inf" (e.g. an infinite white point)
    std::span<const std::string_view> choices;  // for ParamType::choice
    std::string_view default_choice;
};

// Parameter values for one run of an operator, by name. Filled with the defaults by
// default_values(), then overridden by set_param().
class ParamValues {
public:
    double number(std::string_view name) const;  // real or integer; throws if unset (auto)
    std::optional<double> optional_number(std::string_view name) const;  // nullopt: auto
    bool flag(std::string_view name) const;
    const std::string& choice(std::string_view name) const;
    // The text a value was given as ("" for defaults), for callers that need it exactly.
    const std::string& text(std::string_view name) const;

    void set_number(std::string_view name, std::optional<double> value);
    void set_choice(std::string_view name, std::string value);
    void set_text(std::string_view name, std::string text);

private:
    struct Entry {
        std::string name;
        std::optional<double> number;
        std::string text;
    };
    const Entry& find(std::string_view name) const;
    Entry& find_or_add(std::string_view name);
    std::vector<Entry> entries_;
};

struct OperatorSpec {
    std::string_view name;         // command name: "clamp-gamma"
    std::string_view summary;      // one line
    std::string_view description;  // a paragraph: the formula, what it is good for
    std::string_view reference;    // the paper or the assignment section
    OutputKind output = OutputKind::display_linear;
    std::span<const ParamSpec> params;
    Image (*apply)(const Image& image, const ParamValues& values) = nullptr;
};

// Every operator, in the order `hdrtone list` shows them.
std::span<const OperatorSpec* const> operators();
const OperatorSpec* find_operator(std::string_view name);
const ParamSpec* find_param(const OperatorSpec& op, std::string_view name);

ParamValues default_values(std::span<const ParamSpec> params);
ParamValues default_values(const OperatorSpec& op);
// Parses `text` as the value of `param`, checking its type and range. Throws UsageError with a
// message naming `owner` (an operator or command), the parameter and the accepted range.
void set_param(std::string_view owner, const ParamSpec& param, ParamValues& values,
               std::string_view text);
// The same for the parameter called `name` of `op`; an unknown name is a UsageError too.
void set_param(const OperatorSpec& op, ParamValues& values, std::string_view name,
               std::string_view text);
// "> 0", "[0, 1]", "any", "none|golden|punchy": for help texts and error messages.
std::string describe_range(const ParamSpec& param);
std::string describe_default(const ParamSpec& param);
std::string_view output_kind_name(OutputKind kind);

// Runs `op` on `image` with `values`: the one entry point the tools use.
Image tone_map(const OperatorSpec& op, const Image& image, const ParamValues& values);

}  // namespace hdrtone
