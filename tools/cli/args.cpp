// SPDX-License-Identifier: MIT
#include "cli/args.hpp"

#include "hdrtone/error.hpp"

namespace hdrtone::cli {

bool wants_help(std::span<char* const> args) {
    for (std::string_view a : args) {
        if (a == "--") return false;
        if (a == "--help" || a == "-h") return true;
    }
    return false;
}

std::vector<std::string> parse_args(std::span<char* const> args, std::span<OptionGroup> groups) {
    std::vector<std::string> positional;
    bool options_done = false;
    for (std::size_t i = 0; i < args.size(); ++i) {
        std::string_view a = args[i];
        if (options_done || a == "-" || a.substr(0, 2) != "--") {
            if (!options_done && a.size() > 1 && a[0] == '-' && !(a[1] >= '0' && a[1] <= '9')) {
                throw UsageError("unknown option " + std::string(a) +
                                 " (options are written --name)");
            }
            positional.emplace_back(a);
            continue;
        }
        if (a == "--") {
            options_done = true;
            continue;
        }
        std::string_view name = a.substr(2);
        std::string_view value;
        bool has_value = false;
        if (auto eq = name.find('='); eq != std::string_view::npos) {
            value = name.substr(eq + 1);
            name = name.substr(0, eq);
            has_value = true;
        }
        OptionGroup* group = nullptr;
        const ParamSpec* spec = nullptr;
        for (OptionGroup& g : groups) {
            for (const ParamSpec& p : g.specs) {
                if (p.name == name) {
                    group = &g;
                    spec = &p;
                }
            }
            if (spec) break;
        }
        if (!spec) {
            std::string known;
            for (const OptionGroup& g : groups)
                for (const ParamSpec& p : g.specs) known += (known.empty() ? "" : ", ") + ("--" + std::string(p.name));
            throw UsageError("unknown option --" + std::string(name) +
                             (known.empty() ? "" : " (options: " + known + ")"));
        }
        if (spec->type != ParamType::flag && !has_value) {
            if (i + 1 >= args.size()) {
                throw UsageError("--" + std::string(name) + " needs a value");
            }
            value = args[++i];
        }
        set_param(group->owner, *spec, *group->values, value);
    }
    return positional;
}

}  // namespace hdrtone::cli
