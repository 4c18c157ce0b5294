// SPDX-License-Identifier: MIT
// libFuzzer target for the command-line parser and the parameters it lets through.
// The input is split at NUL bytes into arguments; the first names an operator (or, when it
// names none, its first byte picks one). The arguments are parsed as run_operator parses them
// (operator, pipeline, input and output options); what parses is run through tone_map on a
// small image with hostile values (NaN, Inf, negative, tiny, huge), and the result must be
// finite, and in [0, 1] unless --encode linear was asked for. Help texts are generated too.
// No files are read or written.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/common.hpp"
#include "cli/help.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/registry.hpp"

namespace {

[[noreturn]] void fail(const std::string& what) {
    std::fprintf(stderr, "cli_fuzzer: %s\n", what.c_str());
    std::abort();
}

hdrtone::Image hostile_image() {
    hdrtone::Image img(7, 5);
    const float special[] = {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN(),
                             std::numeric_limits<float>::infinity(), 1e-30f, 3e38f,
                             -std::numeric_limits<float>::infinity(), 1.0f};
    std::size_t i = 0;
    for (float& v : img.values()) {
        v = (i % 5 == 0) ? special[(i / 5) % 8] : 0.01f * static_cast<float>(i);
        ++i;
    }
    return img;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::string> words(1);
    for (std::size_t i = 0; i < size && words.size() < 64; ++i) {
        if (data[i] == 0) words.emplace_back();
        else words.back() += static_cast<char>(data[i]);
    }
    const auto ops = hdrtone::operators();
    const hdrtone::OperatorSpec* op = hdrtone::find_operator(words[0]);
    if (!op) op = ops[(words[0].empty() ? 0 : static_cast<unsigned char>(words[0][0])) % ops.size()];
    std::vector<char*> argv;
    for (std::size_t i = 1; i < words.size(); ++i) argv.push_back(words[i].data());
    std::span<char* const> args(argv);

    using namespace hdrtone;
    if (cli::wants_help(args)) {
        if (cli::operator_help(*op, "fuzz").empty()) fail("empty help");
        return 0;
    }
    ParamValues params = cli::operator_defaults(*op);
    std::vector<cli::OptionGroup> groups = cli::operator_option_groups(*op, params);
    try {
        auto positional = cli::parse_args(args, groups);
        WriteOptions out = cli::write_options(params, Range::ldr);
        if (positional.size() == 2) cli::check_output(positional[1], out, params, positional[0]);
        params.set_number("threads", 1);  // threads are not what this target is about
        cli::read_options(params);
    } catch (const UsageError& e) {
        if (std::string_view(e.what()).empty()) fail("empty usage message");
        return 0;
    }
    Image result;
    try {
        result = tone_map(*op, hostile_image(), params);
    } catch (const UsageError&) {
        return 0;  // parameters only checkable with the image (reported as usage errors)
    } catch (const Error&) {
        return 0;
    }
    const bool bounded = op->output == OutputKind::display_encoded || params.text("encode") != "linear";
    for (float v : result.values()) {
        if (!std::isfinite(v)) fail(std::string(op->name) + " produced a non-finite value");
        if (bounded && (v < 0.0f || v > 1.0f)) fail(std::string(op->name) + " produced a value outside [0, 1]");
    }
    return 0;
}
