// SPDX-License-Identifier: MIT
// The tools agree with the registry: one hdrtone-<name> executable per operator and no
// other (the build and the registry read the one list, src/tmo/operators.def), `hdrtone list` and
// `hdrtone help` show every parameter (the operator's and the pipeline's) and the output
// kind, and bad pipeline values are usage errors (exit status 2).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "hdrtone/registry.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

std::set<std::string> registry_names() {
    std::set<std::string> names;
    for (const OperatorSpec* op : operators()) names.insert(std::string(op->name));
    return names;
}

TEST(Registry, OneExecutablePerOperatorAndViceVersa) {
    std::set<std::string> executables;
    for (const auto& entry : std::filesystem::directory_iterator(test::bin_dir())) {
        const std::string file = entry.path().filename().string();
        if (file.rfind("hdrtone-", 0) == 0) executables.insert(file.substr(8));
    }
    EXPECT_EQ(executables, registry_names()) << "build/bin/hdrtone-<name> must match the registry";
}

TEST(Registry, ListMentionsEveryParameterOfEveryOperator) {
    const test::RunResult r = test::run_tool("hdrtone", {"list"});
    ASSERT_EQ(r.status, 0) << r.err;
    for (const OperatorSpec* op : operators()) {
        const auto at = r.out.find(std::string(op->name) + "  (" + std::string(output_kind_name(op->output)) + ")");
        ASSERT_NE(at, std::string::npos) << op->name;
        // this operator's block ends where the next starts (a blank line)
        const std::string block = r.out.substr(at, r.out.find("\n\n", at) - at);
        for (const ParamSpec& p : op->params)
            EXPECT_NE(block.find("--" + std::string(p.name) + " "), std::string::npos) << op->name << " --" << p.name;
        for (const ParamSpec& p : pipeline_params(*op))
            EXPECT_NE(block.find("--" + std::string(p.name) + " "), std::string::npos) << op->name << " --" << p.name;
    }
}

TEST(Registry, HelpSaysTheOutputKind) {
    for (const OperatorSpec* op : operators()) {
        const test::RunResult r = test::run_tool("hdrtone", {"help", std::string(op->name)});
        ASSERT_EQ(r.status, 0) << op->name;
        EXPECT_NE(r.out.find("output: " + std::string(output_kind_name(op->output))), std::string::npos) << op->name;
        EXPECT_EQ(r.out.find("\n  --encode ") != std::string::npos, op->output == OutputKind::display_linear) << op->name;
    }
}

TEST(Registry, BadPipelineValuesExitWithStatus2) {
    test::TempDir dir;
    ASSERT_EQ(test::run_tool("hdrtone", {"scene", (dir / "s.ppm").string(), "--width", "64", "--height", "40"}).status, 0);
    const std::string in = (dir / "s.ppm").string(), out = (dir / "o.ppm").string();
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"reinhard02", in, out, "--encode", "gamma:0"},
          {"reinhard02", in, out, "--encode", "log"},
          {"drago03", in, out, "--exposure", "abc"},
          {"agx", in, out, "--encode", "srgb"},  // display-encoded: no --encode
          {"reinhard02", in, out, "--white", "-1"}}) {
        const test::RunResult r = test::run_tool("hdrtone", args);
        EXPECT_EQ(r.status, 2) << args[0] << " " << args[3] << " " << args[4] << ": " << r.err;
        EXPECT_FALSE(std::filesystem::exists(out));
    }
    const test::RunResult bad = test::run_tool("hdrtone", {"reinhard02", in, out, "--encode", "gamma:0"});
    EXPECT_NE(bad.err.find("--encode expects gamma:G"), std::string::npos) << bad.err;
    // and good values work, through the per-operator executable too
    EXPECT_EQ(test::run_tool("hdrtone-reinhard02", {in, out, "--encode", "gamma:2.2", "--exposure=-1", "--local"}).status, 0);
    EXPECT_TRUE(std::filesystem::exists(out));
    EXPECT_EQ(test::run_tool("hdrtone-agx", {in, out, "--look", "punchy", "--force"}).status, 0);
}

}  // namespace
}  // namespace hdrtone
