// SPDX-License-Identifier: MIT
#include "cli/preset.hpp"


#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "cli/batch.hpp"
#include "cli/common.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"

namespace hdrtone::cli {

namespace {

constexpr std::array<ParamSpec, 2> preset_specs{{
    {.name = "preset",
     .type = ParamType::text,
     .help = "read options from FILE (name = value lines) before the command line's",
     .auto_default = "none",
     .text_syntax = "FILE"},
    {.name = "save-preset",
     .type = ParamType::text,
     .help = "write the options that differ from their defaults to FILE, for --preset",
     .auto_default = "none",
     .text_syntax = "FILE"},
}};

constexpr std::uint64_t max_preset_bytes = 1 << 20;

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
        s.remove_suffix(1);
    return s;
}

// The value of one setting as --preset reads it back; "" when it has its default.
std::string changed_value(const ParamSpec& p, const ParamValues& values,
                          const ParamValues& defaults) {
    switch (p.type) {
        case ParamType::flag:
            return values.flag(p.name) == defaults.flag(p.name) ? ""
                   : values.flag(p.name)                        ? "true"
                                                                : "false";
        case ParamType::choice:
        case ParamType::text:
            return values.text(p.name) == defaults.text(p.name) ? "" : values.text(p.name);
        default:
            break;
    }
    const auto v = values.optional_number(p.name);
    if (!v || v == defaults.optional_number(p.name)) return "";
    if (std::isinf(*v)) return "inf";
    char buf[32];
    auto [end, ec] =
        std::to_chars(buf, buf + sizeof buf, *v);  // shortest text that reads back exactly
    return std::string(buf, ec == std::errc() ? end : buf);
}

}  // namespace

std::span<const ParamSpec> preset_options() { return preset_specs; }

void add_preset_files(const ParamValues& extra, std::vector<std::string>& inputs,
                      std::vector<std::string>& outputs) {
    if (const std::string& in = extra.text("preset"); !in.empty()) inputs.push_back(in);
    if (const std::string& out = extra.text("save-preset"); !out.empty()) outputs.push_back(out);
}

bool write_preset_only(std::span<const std::string> positional, const ParamValues& extra,
                       bool force, const std::string& preset) {
    if (!positional.empty() || extra.text("save-preset").empty() || !extra.text("out-dir").empty())
        return false;
    std::vector<std::string> inputs, outputs;
    add_preset_files(extra, inputs, outputs);
    check_outputs(inputs, outputs, force);
    write_text_file(outputs.front(), preset);
    return true;
}

void apply_preset(const std::string& path, std::span<OptionGroup> settings) {
    const std::vector<unsigned char> bytes = read_file(path, max_preset_bytes);
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    std::uint64_t line = 0;
    for (std::size_t start = 0; start < text.size();) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        const std::string_view raw = text.substr(start, end - start);
        const FilePosition at{start, ++line};
        start = end + 1;
        const std::string_view content = trim(raw);
        if (content.empty() || content.front() == '#') continue;
        const std::size_t eq = content.find('=');
        if (eq == std::string_view::npos)
            throw Error(path, at, "expected name = value, got " + quote_name(content));
        const std::string_view name = trim(content.substr(0, eq));
        const std::string_view value = trim(content.substr(eq + 1));
        const ParamSpec* spec = nullptr;
        OptionGroup* group = nullptr;
        for (OptionGroup& g : settings) {
            for (const ParamSpec& p : g.specs)
                if (p.name == name) spec = &p;
            if (spec) {
                group = &g;
                break;
            }
        }
        if (!spec)
            throw Error(path, at,
                        "unknown option " + quote_name(name) + " (names are written without --)");
        if (spec->type == ParamType::flag && value != "true" && value != "false")
            throw Error(path, at,
                        std::string(name) + " is a switch: expected true or false, got " +
                            quote_name(value));
        try {
            set_param(group->owner, *spec, *group->values, value);
        } catch (const UsageError& e) {
            throw Error(path, at, e.what());
        }
    }
}

std::vector<std::string> parse_command_line(std::span<char* const> args,
                                            std::span<OptionGroup> settings, ParamValues& extra) {
    extra.merge(default_values(batch_options()));
    extra.merge(default_values(preset_options()));
    std::vector<OptionGroup> groups(settings.begin(), settings.end());
    groups.push_back({"", batch_options(), &extra});
    groups.push_back({"", preset_options(), &extra});
    std::vector<std::string> positional = parse_args(args, groups);
    const std::string preset = extra.text("preset");
    if (preset.empty()) return positional;
    for (OptionGroup& g : settings) g.values->merge(default_values(g.specs));
    apply_preset(preset, settings);
    return parse_args(args, groups);  // again, so that the command line wins
}

std::string preset_text(std::string_view heading, std::span<const OptionGroup> settings) {
    std::string out;
    for (std::size_t at = 0; at < heading.size();) {
        const std::size_t end = std::min(heading.find('\n', at), heading.size());
        out += "# " + std::string(heading.substr(at, end - at)) + "\n";
        at = end + 1;
    }
    for (const OptionGroup& g : settings) {
        const ParamValues defaults = default_values(g.specs);
        for (const ParamSpec& p : g.specs) {
            const std::string value = changed_value(p, *g.values, defaults);
            if (value.empty()) continue;
            if (value.find_first_of("\n\r") != std::string::npos || trim(value) != value)
                throw UsageError(
                    "--" + std::string(p.name) + " " + quote_name(value) +
                    " cannot be saved in a preset (line breaks or surrounding spaces)");
            out += std::string(p.name) + " = " + value + "\n";
        }
    }
    return out;
}

void write_text_file(const std::string& path, const std::string& text) {
    write_file(path, std::span(reinterpret_cast<const unsigned char*>(text.data()), text.size()));
}

}  // namespace hdrtone::cli
