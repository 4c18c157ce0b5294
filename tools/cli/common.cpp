// SPDX-License-Identifier: MIT
#include "cli/common.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <limits>
#include <iostream>
#include <new>

#include <signal.h>

#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone::cli {

namespace {

constexpr std::array<std::string_view, 2> input_encodings{"linear", "srgb"};

// "" when `text` is a byte count with an optional K, M, G or T suffix (powers of 1024).
std::string check_bytes(std::string_view text) {
    std::uint64_t n = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
    const std::string_view suffix(end, text.data() + text.size() - end);
    const bool ok = !text.empty() && ec == std::errc() && n > 0 &&
                    (suffix.empty() || (suffix.size() == 1 && std::string_view("KMGT").find(suffix[0]) != std::string_view::npos));
    return ok ? "" : "a positive number of bytes, optionally with K, M, G or T (e.g. 4G)";
}

std::uint64_t parse_bytes(std::string_view text) {
    std::uint64_t n = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
    int shift = 0;
    if (end != text.data() + text.size()) shift = 10 * (1 + static_cast<int>(std::string_view("KMGT").find(*end)));
    if (shift > 0 && n > (std::numeric_limits<std::uint64_t>::max() >> shift)) return std::numeric_limits<std::uint64_t>::max();
    return n << shift;
}

// Half of MemTotal in /proc/meminfo, else 16 GiB.
std::uint64_t default_memory_limit() {
    std::ifstream meminfo("/proc/meminfo");
    std::string key, unit;
    std::uint64_t kib = 0;
    while (meminfo >> key >> kib >> unit)
        if (key == "MemTotal:" && unit == "kB" && kib > 0) return kib / 2 * 1024;
    return std::uint64_t{16} << 30;
}

constexpr std::array<ParamSpec, 5> general_input_specs{{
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
    {.name = "max-memory", .type = ParamType::text,
     .help = "refuse inputs whose processing would need more memory than this (estimated before "
             "reading the pixels)",
     .auto_default = "half the physical memory (/proc/meminfo), else 16G",
     .text_syntax = "BYTES[K|M|G|T]", .check_text = check_bytes},
    {.name = "keep-primaries", .type = ParamType::flag,
     .help = "keep the primaries a file declares (OpenEXR chromaticities, Radiance PRIMARIES=) instead "
             "of converting to linear Rec. 709 / D65"},
}};

// The general input options, then every format's own (--part, --layer, ...).
const std::vector<ParamSpec>& input_specs() {
    static const std::vector<ParamSpec> specs = [] {
        std::vector<ParamSpec> v(general_input_specs.begin(), general_input_specs.end());
        for (const Format& f : formats()) v.insert(v.end(), f.read_params.begin(), f.read_params.end());
        return v;
    }();
    return specs;
}

// The names of the formats that can be written, for --format.
std::span<const std::string_view> format_names() {
    static const std::vector<std::string_view> names = [] {
        std::vector<std::string_view> n;
        for (const Format& f : formats())
            if (f.can_write()) n.push_back(f.name);
        return n;
    }();
    return names;
}

// --force, --format, then every format's own write options (--binary, --bits, ...).
const std::vector<ParamSpec>& output_specs() {
    static const std::vector<ParamSpec> specs = [] {
        std::vector<ParamSpec> v{
            {.name = "force", .type = ParamType::flag, .help = "allow writing over the input file"},
            {.name = "format", .type = ParamType::choice, .help = "output format (needed when OUT is -)",
             .auto_default = "from OUT's extension", .choices = format_names()},
        };
        for (const Format& f : formats()) v.insert(v.end(), f.write_params.begin(), f.write_params.end());
        return v;
    }();
    return specs;
}

}  // namespace

std::span<const ParamSpec> input_options() { return input_specs(); }
std::span<const ParamSpec> output_options() { return output_specs(); }

ReadOptions read_options(const ParamValues& values, std::uint64_t bytes_per_pixel) {
    if (auto t = values.optional_number("threads")) set_thread_limit(static_cast<int>(*t));
    ReadOptions r;
    r.max_pixels = static_cast<std::uint64_t>(values.number("max-pixels"));
    const std::string& memory = values.text("max-memory");
    r.max_memory = memory.empty() ? default_memory_limit() : parse_bytes(memory);
    r.bytes_per_pixel = bytes_per_pixel;
    if (values.choice("input-encoding") == "srgb") r.input_encoding = InputEncoding::srgb;
    r.keep_primaries = values.flag("keep-primaries");
    r.exr.part = values.text("part");
    r.exr.layer = values.text("layer");
    for (const ParamSpec& p : input_specs())
        if (p.assign) p.assign(&r, values, p);
    return r;
}

WriteOptions write_options(const ParamValues& values, Range range) {
    WriteOptions w;
    w.range = range;
    w.format = values.choice("format");
    // Every format's own options, through their declarations (they are bound to WriteOptions).
    for (const ParamSpec& p : output_specs())
        if (p.assign) p.assign(&w, values, p);
    return w;
}

namespace {

// Whether two paths name the same file: the same inode when both exist, else the same
// absolute path once "." and ".." and symbolic links of the existing part are resolved.
bool same_file(const std::string& a, const std::string& b) {
    std::error_code ec;
    if (std::filesystem::equivalent(a, b, ec) && !ec) return true;
    const auto ca = std::filesystem::weakly_canonical(std::filesystem::absolute(a, ec), ec);
    if (ec) return false;
    const auto cb = std::filesystem::weakly_canonical(std::filesystem::absolute(b, ec), ec);
    return !ec && ca == cb;
}

}  // namespace

void check_outputs(std::span<const std::string> inputs, std::span<const std::string> outputs, bool force) {
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        const std::string& out = outputs[i];
        const std::string out_file = out == "-" ? "/dev/stdout" : out;
        for (const std::string& in : inputs) {
            if (force || (in == "-" && out == "-")) continue;
            const std::string in_file = in == "-" ? "/dev/stdin" : in;
            // Through "-" only the inode counts (stdin or stdout redirected from or to the file).
            const bool same = in == "-" || out == "-" ? [&] {
                std::error_code ec;
                return std::filesystem::equivalent(in_file, out_file, ec) && !ec;
            }() : same_file(in_file, out_file);
            if (same) {
                throw UsageError("output " + quote_name(out) + " is the input file" +
                                 (in == "-" || out == "-" ? " (through a redirection)" : "") +
                                 "; refusing to overwrite it (use --force)");
            }
        }
        for (std::size_t j = 0; j < i; ++j) {
            if (out == "-" ? outputs[j] == "-" : outputs[j] != "-" && same_file(outputs[j], out))
                throw UsageError("outputs " + quote_name(outputs[j]) + " and " + quote_name(out) + " are the same file; each output needs its own");
        }
    }
}

std::vector<const OperatorSpec*> operator_list(const std::string& list) {
    if (list.empty()) return {operators().begin(), operators().end()};
    std::vector<const OperatorSpec*> ops;
    std::size_t begin = 0;
    while (begin <= list.size()) {
        const std::size_t end = std::min(list.find(',', begin), list.size());
        const std::string name = list.substr(begin, end - begin);
        const OperatorSpec* op = find_operator(name);
        if (!op) {
            std::string known;
            for (const OperatorSpec* o : operators())
                known += (known.empty() ? "" : ", ") + std::string(o->name);
            throw UsageError("--ops: unknown operator \"" + name + "\" (operators: " + known + ")");
        }
        if (std::find(ops.begin(), ops.end(), op) == ops.end()) ops.push_back(op);
        begin = end + 1;
    }
    return ops;
}

void check_output(const std::string& path, const WriteOptions& options, const ParamValues& values,
                  const std::string& input_path) {
    if (path == "-" && options.format.empty()) throw UsageError("writing to stdout (-) needs --format");
    if (options.format.empty()) format_for_path(path);
    const std::string inputs[] = {input_path};
    const std::string outputs[] = {path};
    check_outputs(input_path.empty() ? std::span<const std::string>() : std::span<const std::string>(inputs),
                  outputs, values.flag("force"));
}

LoadedImage load(const std::string& path, const ReadOptions& options, std::string_view program) {
    LoadedImage loaded;
    const std::string name = path == "-" ? "<stdin>" : path;
    try {
        if (path == "-") {
            std::vector<unsigned char> bytes;
            read_stream(stdin, name, options.max_memory, bytes);
            loaded = decode_image(bytes, name, options);
        } else {
            loaded = read_image(path, options);
        }
    } catch (const std::bad_alloc&) {
        throw Error(name, "out of memory while decoding the image (see --max-memory)");
    }
    for (const std::string& w : loaded.warnings) warn(program, w);
    return loaded;
}

void save(const std::string& path, const Image& image, const WriteOptions& options,
          const ParamValues& values, const std::string& input_path, std::string_view program) {
    WriteReport report;
    check_output(path, options, values, input_path);
    if (path == "-") {
        std::vector<unsigned char> bytes;
        try {
            bytes = encode_image(image, *find_format(options.format), options, &report);
        } catch (const std::bad_alloc&) {
            throw Error("<stdout>", "out of memory while encoding the output");
        }
        if (std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size() || std::fflush(stdout) != 0)
            throw Error("<stdout>", "cannot write");
    } else {
        try {
            report = write_image(path, image, options);
        } catch (const std::bad_alloc&) {
            throw Error(path, "out of memory while encoding the output file");
        }
    }
    // Writers do not know the file's name (they write to a ByteSink): it is added here.
    for (const std::string& w : report.warnings) warn(program, quote_name(path == "-" ? "<stdout>" : path) + ": " + w);
}

namespace {

extern "C" void remove_temporary_files_and_die(int signal) {
    remove_temporary_files();
    std::signal(signal, SIG_DFL);
    std::raise(signal);  // delivered with the default action once the handler returns
}

}  // namespace

void install_cleanup_handlers() {
    for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction old {};
        if (::sigaction(signal, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;
        struct sigaction action {};
        action.sa_handler = remove_temporary_files_and_die;
        sigemptyset(&action.sa_mask);
        ::sigaction(signal, &action, nullptr);
    }
    std::signal(SIGXFSZ, SIG_IGN);
}

namespace {

std::function<void(std::string_view)>& diagnostic_sink() {
    static std::function<void(std::string_view)> sink;
    return sink;
}

}  // namespace

void set_diagnostic_sink(std::function<void(std::string_view)> sink) { diagnostic_sink() = std::move(sink); }

void diagnostic(std::string_view text) {
    if (const auto& sink = diagnostic_sink()) return sink(text);
    std::cerr << text << '\n';
}

void warn(std::string_view program, std::string_view message) {
    diagnostic(std::string(program) + ": warning: " + std::string(message));
}

void warn_invalid_inputs(std::string_view program, const std::string& in, const ToneMapReport& found) {
    if (found.non_finite + found.negative == 0) return;
    warn(program, quote_name(in) + ": " + std::to_string(found.non_finite) + " NaN or infinite and " +
                      std::to_string(found.negative) + " negative input values were treated as 0");
}

void print_curve(const OperatorSpec& op, const ParamValues& values, const ToneMapReport& found) {
    if (!op.has_curve || !values.flag("print-curve") || found.curve_table.empty()) return;
    std::string_view table = found.curve_table;
    if (table.back() == '\n') table.remove_suffix(1);
    diagnostic(table);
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
