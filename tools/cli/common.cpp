// SPDX-License-Identifier: MIT
#include "cli/common.hpp"

#include <array>
#include <charconv>
#include <cstdio>
#include <iostream>
#include <new>

#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone::cli {

namespace {

constexpr std::array<std::string_view, 2> input_encodings{"linear", "srgb"};

constexpr std::array<ParamSpec, 3> input_specs{{
    {.name = "threads", .type = ParamType::integer,
     .help = "worker threads (results do not depend on it)", .auto_default = "all cores",
     .min = 1, .max = 1024},
    {.name = "max-pixels", .type = ParamType::integer,
     .help = "refuse input images with more pixels than this", .default_value = 268435456.0,
     .min = 1, .max = 9.2e18},
    {.name = "input-encoding", .type = ParamType::choice,
     .help = "how LDR inputs (BMP, PNG, netpbm without #MAX) are decoded: as stored (value / max) "
             "or with the sRGB EOTF",
     .choices = input_encodings, .default_choice = "linear"},
}};

// The names of the format table, for --format.
std::span<const std::string_view> format_names() {
    static const std::vector<std::string_view> names = [] {
        std::vector<std::string_view> n;
        for (const Format& f : formats()) n.push_back(f.name);
        return n;
    }();
    return names;
}

constexpr std::array<std::string_view, 2> bits_choices{"8", "16"};

const std::array<ParamSpec, 4>& output_specs() {
    static const std::array<ParamSpec, 4> specs{{
        {.name = "force", .type = ParamType::flag, .help = "allow writing over the input file"},
        {.name = "format", .type = ParamType::choice,
         .help = "output format (needed when OUT is -)",
         .auto_default = "from OUT's extension", .choices = format_names()},
        {.name = "binary", .type = ParamType::flag, .help = "PPM: write binary P6 instead of plain P3"},
        {.name = "bits", .type = ParamType::choice, .help = "PNG: bits per sample",
         .choices = bits_choices, .default_choice = "8"},
    }};
    return specs;
}

constexpr ParamSpec resolution_spec{
    .name = "resolution", .type = ParamType::integer,
    .help = "colour resolution c of HDR PPM output",
    .auto_default = "2^30 (P3), 65535 (P6)", .min = 1, .max = 9.2233720368547758e18};

}  // namespace

std::span<const ParamSpec> input_options() { return input_specs; }
std::span<const ParamSpec> output_options() { return output_specs(); }
const ParamSpec& resolution_option() { return resolution_spec; }

ReadOptions read_options(const ParamValues& values) {
    if (auto t = values.optional_number("threads")) set_thread_limit(static_cast<int>(*t));
    ReadOptions r;
    r.max_pixels = static_cast<std::uint64_t>(values.number("max-pixels"));
    if (values.choice("input-encoding") == "srgb") r.input_encoding = InputEncoding::srgb;
    return r;
}

WriteOptions write_options(const ParamValues& values, Range range) {
    WriteOptions w;
    w.range = range;
    w.format = values.choice("format");
    w.binary = values.flag("binary");
    w.bits = values.choice("bits") == "16" ? 16 : 8;
    return w;
}

void check_output(const std::string& path, const WriteOptions& options) {
    if (path == "-" && options.format.empty()) throw UsageError("writing to stdout (-) needs --format");
    if (options.format.empty()) format_for_path(path);
}

LoadedImage load(const std::string& path, const ReadOptions& options, std::string_view program) {
    LoadedImage loaded;
    if (path == "-") {
        std::vector<unsigned char> bytes;
        unsigned char block[65536];
        for (std::size_t n; (n = std::fread(block, 1, sizeof block, stdin)) > 0;) bytes.insert(bytes.end(), block, block + n);
        loaded = decode_image(bytes, "<stdin>", options);
    } else {
        loaded = read_image(path, options);
    }
    for (const std::string& w : loaded.warnings) warn(program, w);
    return loaded;
}

void save(const std::string& path, const Image& image, const WriteOptions& options,
          const ParamValues& values, const std::string& input_path, std::string_view program) {
    WriteReport report;
    check_output(path, options);
    if (path == "-") {
        std::vector<unsigned char> bytes = encode_image(image, *find_format(options.format), options, &report);
        if (std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size() || std::fflush(stdout) != 0)
            throw Error("<stdout>", "cannot write");
    } else {
        std::error_code ec;
        if (input_path != "-" && !values.flag("force") && std::filesystem::equivalent(input_path, path, ec)) {
            throw UsageError("output " + path + " is the input file; refusing to overwrite it (use --force)");
        }
        report = write_image(path, image, options);
    }
    for (const std::string& w : report.warnings) warn(program, w);
}

void warn(std::string_view program, std::string_view message) {
    std::cerr << program << ": warning: " << message << '\n';
}

int guarded(std::string_view program, const std::function<int()>& body) {
    try {
        return body();
    } catch (const UsageError& e) {
        std::cerr << program << ": " << e.what() << '\n';
        return 2;
    } catch (const Error& e) {
        std::cerr << program << ": " << e.what() << '\n';
        return 1;
    } catch (const std::bad_alloc&) {
        std::cerr << program << ": out of memory\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << program << ": " << e.what() << '\n';
        return 1;
    }
}

void expect_positional(std::string_view program, std::span<const std::string> positional,
                       std::size_t count, std::string_view usage) {
    if (positional.size() != count) {
        throw UsageError("expected " + std::to_string(count) + " file argument" + (count == 1 ? "" : "s") +
                         ", got " + std::to_string(positional.size()) + "\nusage: " + std::string(program) +
                         " " + std::string(usage));
    }
}

}  // namespace hdrtone::cli
