// SPDX-License-Identifier: MIT
#include "cli/help.hpp"

#include <iostream>
#include <sstream>

#include "cli/args.hpp"
#include "cli/batch.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/preset.hpp"
#include "cli/sequence.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/version.hpp"

namespace hdrtone::cli {

namespace {

std::string param_usage(const ParamSpec& p) {
    std::string s = "--" + std::string(p.name);
    if (p.type == ParamType::flag) return s;
    if (p.type == ParamType::choice || p.type == ParamType::text) return s + " " + describe_range(p);
    return s + (p.type == ParamType::integer ? " N" : " X");
}

}  // namespace

std::string version_text() { return "hdrtone " + std::string(version()); }

std::string options_help(std::span<const ParamSpec> options) {
    std::ostringstream out;
    for (const ParamSpec& p : options) {
        std::string usage = "  " + param_usage(p);
        out << usage;
        out << std::string(usage.size() < 26 ? 26 - usage.size() : 1, ' ') << p.help;
        if (!p.unit.empty() && p.type != ParamType::text) out << " [" << p.unit << "]";
        if (p.type != ParamType::flag) {
            out << " (default " << describe_default(p);
            if (p.type != ParamType::choice && p.type != ParamType::text) out << "; range " << describe_range(p);
            out << ")";
        }
        out << '\n';
    }
    return out.str();
}

std::string operator_help(const OperatorSpec& op, std::string_view program) {
    std::ostringstream out;
    out << "usage: " << program << " IN OUT";
    for (const ParamSpec& p : op.params) out << " [" << param_usage(p) << "]";
    for (const ParamSpec& p : pipeline_params(op)) out << " [" << param_usage(p) << "]";
    out << "\n       " << program << " IN... --out-dir DIR [options]   (batch, see below)";
    out << "\n\n" << op.name << ": " << op.summary << "\n" << op.description << "\n";
    out << "reference: " << op.reference << "\n";
    out << "output: " << output_kind_name(op.output)
        << (op.output == OutputKind::display_encoded
                ? " (written to the file as it is, no further transfer curve)\n"
                : " (encoded for the display by --encode before it is written)\n");
    if (!op.params.empty()) out << "\noperator options:\n" << options_help(op.params);
    out << "\npipeline options (every operator):\n" << options_help(pipeline_params(op));
    out << "\nfile options:\n" << options_help(input_options()) << options_help(output_options())
        << options_help(operator_output_options(op));
    out << "\nbatch and preset options:\n" << options_help(batch_options()) << options_help(preset_options());
    if (op.scope != Scope::local) out << options_help(sequence_options());
    out << "\nIN is read by content (any supported format, - for stdin); OUT's extension picks the\n"
           "format (- for stdout, with --format). Output is LDR: values clamped to [0, 1], unless\n"
           "--hdr-output keeps them (with --encode linear: the operator's own values).\n";
    out << batch_help() << "The batch form writes PNG unless --format says otherwise; --plot-curve is for one file.\n";
    if (op.scope != Scope::local)
        out << "With --sequence the inputs are the frames of an animation, tone-mapped in order with the\n"
               "image statistics smoothed by a leaky integrator (--fps, --adapt-seconds), so the\n"
               "picture does not jump when a light switches on.\n";
    if (!op.tunables.empty()) {
        out << "\n--auto searches";
        for (std::size_t i = 0; i < op.tunables.size(); ++i) {
            const TunableParam& t = op.tunables[i];
            out << (i == 0 ? " --" : ", --") << t.name << " in [" << t.min << ", " << t.max << "]" << (t.log_scale ? " (log)" : "");
        }
        out << ",\n40 renders of a <= 0.5 Mpx proxy, from the defaults (an automatic default from the value\n"
               "its rule gives); options given on the command line are not tuned. The choice is kept only\n"
               "if the full image scores no lower than without --auto.\n";
    }
    return out.str();
}

std::string main_help() {
    std::ostringstream out;
    out << version_text() << ": HDR image I/O and tone mapping\n\nusage:\n";
    auto line = [&](std::string usage, std::string_view what) {
        out << "  " << usage << std::string(usage.size() < 60 ? 60 - usage.size() : 1, ' ') << what << '\n';
    };
    line("hdrtone <operator> IN OUT [--name value | --name=value]...", "tone-map IN into LDR OUT");
    line("hdrtone <operator> IN... --out-dir DIR [options]", "tone-map many files (see help <operator>)");
    for (const Command& c : commands())
        if (c.listed) line("hdrtone " + std::string(c.name) + (c.usage.empty() ? "" : " ") + std::string(c.usage), c.summary);
    out << "\noperators:\n";
    for (const OperatorSpec* op : operators()) {
        std::string name = "  " + std::string(op->name);
        out << name << std::string(name.size() < 20 ? 20 - name.size() : 1, ' ') << op->summary << '\n';
    }
    out << "\nformats (read by content, written by extension):\n";
    for (const Format& f : formats()) {
        std::string exts;
        for (auto e : f.extensions) exts += (exts.empty() ? "" : " ") + std::string(e);
        out << "  " << f.name << " (" << exts << "): " << f.description << '\n';
    }
    out << "\nexit status: 0 success, 1 file or runtime error, 2 usage error\n";
    return out.str();
}

int run_list(std::span<char* const> args) {
    return guarded("hdrtone list", [&] {
        bool names_only = args.size() == 1 && std::string_view(args[0]) == "--names";
        if (!args.empty() && !names_only) throw UsageError("usage: hdrtone list [--names]");
        for (const OperatorSpec* op : operators()) {
            if (names_only) {
                std::cout << op->name << '\n';
                continue;
            }
            std::cout << op->name << "  (" << output_kind_name(op->output) << ")  " << op->summary << '\n';
            std::cout << options_help(op->params) << options_help(pipeline_params(*op)) << '\n';
        }
        return 0;
    });
}

int run_help(std::span<char* const> args) {
    return guarded("hdrtone help", [&] {
        if (args.empty()) {
            std::cout << main_help();
            return 0;
        }
        if (args.size() != 1) throw UsageError("usage: hdrtone help <operator|command>");
        std::string_view name = args[0];
        if (const OperatorSpec* op = find_operator(name)) {
            std::cout << operator_help(*op, "hdrtone " + std::string(name));
            return 0;
        }
        char help_flag[] = "--help";
        char* help_args[] = {help_flag};
        if (name == "list" || name == "help" || name == "version") {
            std::cout << main_help();
            return 0;
        }
        if (const Command* command = find_command(name)) return command->run(std::span<char* const>(help_args));
        throw UsageError("no operator or command named \"" + std::string(name) + "\" (see hdrtone list)");
    });
}

}  // namespace hdrtone::cli
