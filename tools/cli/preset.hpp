// SPDX-License-Identifier: MIT
#pragma once
// Option files: --preset FILE reads options (one "name = value" a line, # comments) before the
// command line's; --save-preset FILE writes the options that differ from their defaults, in the
// same form, so that a run can be repeated or shared (like Luminance HDR's setting files).

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cli/args.hpp"

namespace hdrtone::cli {

// --preset, --save-preset.
std::span<const ParamSpec> preset_options();

// Parses args into `settings` (the command's options, which presets hold) and into `extra` (the
// batch and preset options, which they do not). With --preset FILE, the settings are set to
// their defaults, then FILE's, then the command line's. Throws UsageError; Error for FILE.
std::vector<std::string> parse_command_line(std::span<char* const> args,
                                            std::span<OptionGroup> settings, ParamValues& extra);

// Appends the --preset file to a run's inputs and the --save-preset file to its outputs, for
// check_outputs.
void add_preset_files(const ParamValues& extra, std::vector<std::string>& inputs,
                      std::vector<std::string>& outputs);

// `COMMAND --save-preset FILE` without files (nor --out-dir): checks FILE as an output and
// writes `preset` to it; false when the command line asks for more.
bool write_preset_only(std::span<const std::string> positional, const ParamValues& extra,
                       bool force, const std::string& preset);

// Applies the options of a preset file to `settings`. Errors name FILE:line.
void apply_preset(const std::string& path, std::span<OptionGroup> settings);
// Every setting that differs from its default, one "name = value" a line, after `heading`
// (written as # comments).
std::string preset_text(std::string_view heading, std::span<const OptionGroup> settings);
// Writes `text` to `path` through the image writer's atomic writer (hdrtone::write_file).
void write_text_file(const std::string& path, const std::string& text);

}  // namespace hdrtone::cli
