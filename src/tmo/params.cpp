// SPDX-License-Identifier: MIT
// Parameter values, their parsing and their range checks, driven by the registry's ParamSpec.

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "hdrtone/error.hpp"
#include "hdrtone/registry.hpp"

namespace hdrtone {

namespace {

std::string number_text(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[32];
    // Defaults often come from float fields: print 2.2f as "2.2", not 2.200000047683716.
    const float f = static_cast<float>(v);
    auto [end, ec] = static_cast<double>(f) == v ? std::to_chars(buf, buf + sizeof buf, f)
                                                 : std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, end);
}

[[noreturn]] void bad_value(std::string_view owner, const ParamSpec& p, std::string_view text,
                            const std::string& expected) {
    const std::string prefix = owner.empty() ? "" : std::string(owner) + ": ";
    throw UsageError(prefix + "--" + std::string(p.name) + " expects " + expected +
                     ", got \"" + std::string(text) + "\"");
}

}  // namespace

const ParamValues::Entry& ParamValues::find(std::string_view name) const {
    for (const Entry& e : entries_)
        if (e.name == name) return e;
    throw std::logic_error("no parameter named " + std::string(name));
}

ParamValues::Entry& ParamValues::find_or_add(std::string_view name) {
    for (Entry& e : entries_)
        if (e.name == name) return e;
    entries_.push_back({std::string(name), std::nullopt, {}});
    return entries_.back();
}

double ParamValues::number(std::string_view name) const {
    const Entry& e = find(name);
    if (!e.number) throw std::logic_error("parameter " + std::string(name) + " is automatic");
    return *e.number;
}

std::optional<double> ParamValues::optional_number(std::string_view name) const { return find(name).number; }
bool ParamValues::flag(std::string_view name) const { return find(name).number.value_or(0) != 0; }
const std::string& ParamValues::choice(std::string_view name) const { return find(name).text; }
const std::string& ParamValues::text(std::string_view name) const { return find(name).text; }
void ParamValues::set_text(std::string_view name, std::string text) { find_or_add(name).text = std::move(text); }
void ParamValues::set_number(std::string_view name, std::optional<double> value) { find_or_add(name).number = value; }
void ParamValues::merge(const ParamValues& other) {
    for (const Entry& e : other.entries_) find_or_add(e.name) = e;
}
void ParamValues::set_choice(std::string_view name, std::string value) { find_or_add(name).text = std::move(value); }

const ParamSpec* find_param(const OperatorSpec& op, std::string_view name) {
    for (const ParamSpec& p : op.params)
        if (p.name == name) return &p;
    for (const ParamSpec& p : pipeline_params(op))
        if (p.name == name) return &p;
    return nullptr;
}

ParamValues default_values(const OperatorSpec& op) {
    ParamValues values = default_values(op.params);
    for (const ParamSpec& p : pipeline_params(op)) {
        ParamValues one = default_values(std::span(&p, 1));
        if (p.type == ParamType::choice || p.type == ParamType::text) {
            values.set_text(p.name, one.text(p.name));
        } else {
            values.set_number(p.name, one.optional_number(p.name));
        }
    }
    return values;
}

ParamValues default_values(std::span<const ParamSpec> params) {
    ParamValues values;
    for (const ParamSpec& p : params) {
        switch (p.type) {
            case ParamType::flag: values.set_number(p.name, 0.0); break;
            case ParamType::choice:
            case ParamType::text: values.set_choice(p.name, std::string(p.default_choice)); break;
            default:
                values.set_number(p.name, p.auto_default.empty() ? std::optional(p.default_value)
                                                                 : std::nullopt);
        }
    }
    return values;
}

std::string describe_range(const ParamSpec& p) {
    if (p.type == ParamType::flag) return "on/off";
    if (p.type == ParamType::text) return std::string(p.text_syntax);
    if (p.type == ParamType::choice) {
        std::string s;
        for (auto c : p.choices) s += (s.empty() ? "" : "|") + std::string(c);
        return s;
    }
    const bool has_min = std::isfinite(p.min), has_max = std::isfinite(p.max);
    std::string s;
    if (!has_min && !has_max) {
        s = "any";
    } else if (!has_max) {
        s = (p.min_exclusive ? "> " : ">= ") + number_text(p.min);
    } else if (!has_min) {
        s = (p.max_exclusive ? "< " : "<= ") + number_text(p.max);
    } else {
        s = (p.min_exclusive ? "(" : "[") + number_text(p.min) + ", " + number_text(p.max) +
            (p.max_exclusive ? ")" : "]");
    }
    return p.allow_infinity ? s + ", or inf" : s;
}

std::string describe_default(const ParamSpec& p) {
    if (!p.auto_default.empty()) return std::string(p.auto_default);
    switch (p.type) {
        case ParamType::flag: return "off";
        case ParamType::choice:
        case ParamType::text: return std::string(p.default_choice);
        default: return number_text(p.default_value);
    }
}

std::string_view output_kind_name(OutputKind kind) {
    return kind == OutputKind::display_linear ? "display-linear" : "display-encoded";
}

void set_param(const OperatorSpec& op, ParamValues& values, std::string_view name, std::string_view text) {
    const ParamSpec* p = find_param(op, name);
    if (!p) {
        std::string known;
        for (const ParamSpec& q : op.params) known += (known.empty() ? "" : ", ") + ("--" + std::string(q.name));
        for (const ParamSpec& q : pipeline_params(op)) known += (known.empty() ? "" : ", ") + ("--" + std::string(q.name));
        throw UsageError(std::string(op.name) + ": unknown option --" + std::string(name) +
                         (known.empty() ? " (it takes no options)" : " (options: " + known + ")"));
    }
    set_param(op.name, *p, values, text);
}

void set_param(std::string_view owner, const ParamSpec& param, ParamValues& values, std::string_view text) {
    const ParamSpec* p = &param;
    const std::string_view name = p->name;
    switch (p->type) {
        case ParamType::flag:
            if (text.empty() || text == "true" || text == "1") {
                values.set_number(name, 1.0);
            } else if (text == "false" || text == "0") {
                values.set_number(name, 0.0);
            } else {
                bad_value(owner, *p, text, "no value (it is a switch)");
            }
            return;
        case ParamType::choice:
            for (auto c : p->choices) {
                if (c == text) {
                    values.set_choice(name, std::string(text));
                    return;
                }
            }
            bad_value(owner, *p, text, "one of " + describe_range(*p));
        case ParamType::text:
            if (text.empty() && !p->check_text) bad_value(owner, *p, text, "a value");
            if (p->check_text) {
                if (std::string expected = p->check_text(text); !expected.empty()) bad_value(owner, *p, text, expected);
            }
            values.set_text(name, std::string(text));
            return;
        default: break;
    }
    double v = 0;
    const char* first = text.data();
    const char* last = text.data() + text.size();
    if (p->type == ParamType::integer) {
        long long i = 0;
        auto [end, ec] = std::from_chars(first, last, i);
        if (text.empty() || ec != std::errc() || end != last) bad_value(owner, *p, text, "an integer");
        v = static_cast<double>(i);
    } else {
        auto [end, ec] = std::from_chars(first, last, v);
        if (text.empty() || ec != std::errc() || end != last || std::isnan(v)) bad_value(owner, *p, text, "a number");
        if (std::isinf(v) && !(p->allow_infinity && v > 0)) bad_value(owner, *p, text, "a finite number");
    }
    if (std::isinf(v)) {
        values.set_number(name, v);
        values.set_text(name, std::string(text));
        return;
    }
    const bool below = p->min_exclusive ? !(v > p->min) : !(v >= p->min);
    const bool above = p->max_exclusive ? !(v < p->max) : !(v <= p->max);
    if (below || above) {
        const std::string range = describe_range(*p);
        bad_value(owner, *p, text, (range[0] == '[' || range[0] == '(' ? "a value in " : "a value ") + range);
    }
    values.set_number(name, v);
    values.set_text(name, std::string(text));
}

}  // namespace hdrtone
