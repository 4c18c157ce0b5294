// SPDX-License-Identifier: MIT
// hdrtone score HDR LDR: TMQI (hdrtone/tmqi.hpp) of an 8-bit tone-mapped image against its HDR
// source; and hdrtone rank HDR: every operator's default result, scored and sorted by Q.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/help.hpp"
#include "hdrtone/color.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/tmqi.hpp"

namespace hdrtone::cli {

namespace {

constexpr std::array<ParamSpec, 3> score_specs{{
    {.name = "map",
     .type = ParamType::text,
     .help = "write the finest scale's structural-fidelity map s (full resolution) as a grey "
             "picture: s 0..1 -> black..white, negative s black (format by extension)",
     .auto_default = "none",
     .text_syntax = "FILE"},
    {.name = "verbose", .type = ParamType::flag, .help = "also print the five scales S_f"},
    {.name = "force", .type = ParamType::flag, .help = "allow --map to write over an input file"},
}};

constexpr std::array<ParamSpec, 3> rank_specs{{
    ops_option,
    {.name = "out-dir",
     .type = ParamType::text,
     .help = "keep each 8-bit result as DIR/OP.png (the folder is created if missing)",
     .auto_default = "none",
     .text_syntax = "DIR"},
    {.name = "force",
     .type = ParamType::flag,
     .help = "allow an output to write over the input file"},
}};

// One fixed notation for Q, S, N and S_f.
std::string fixed6(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6f", v);
    return buf;
}

// The 8-bit code values of the LDR argument, or a usage error saying why it is not an 8-bit
// image: an HDR file, a 16-bit PNG or netpbm, or values that are not k/255.
std::vector<std::uint8_t> ldr_codes(const LoadedImage& ldr, const std::string& path) {
    if (!ldr.info.ldr)
        throw UsageError(quote_name(path) + ": the LDR argument must be an 8-bit image, got an HDR file (" +
                         ldr.info.format + ")");
    for (const auto& [key, value] : ldr.info.fields) {
        if ((key == "bit depth" && value == "16") ||
            (key == "colour resolution" && value != "255" && std::stoull(value) > 255)) {
            throw UsageError(quote_name(path) + ": the LDR argument must be an 8-bit image, got " + key + " " +
                             value);
        }
    }
    try {
        return ldr_code_values(ldr.image);
    } catch (const std::invalid_argument& e) {
        throw UsageError(quote_name(path) + ": the LDR argument must hold 8-bit code values (" + e.what() +
                         ")");
    }
}

// Size checks of TMQI (same size, at least 11x11) as usage errors naming both files.
void check_pair(const Image& hdr, const std::string& hdr_path, int ldr_width, int ldr_height,
                const std::string& ldr_path) {
    auto size = [](int w, int h) { return std::to_string(w) + "x" + std::to_string(h); };
    if (hdr.width() != ldr_width || hdr.height() != ldr_height)
        throw UsageError(quote_name(hdr_path) + " is " + size(hdr.width(), hdr.height()) + " but " + quote_name(ldr_path) +
                         " is " + size(ldr_width, ldr_height) +
                         "; the images must have the same size");
    if (hdr.width() < 11 || hdr.height() < 11)
        throw UsageError(quote_name(hdr_path) + " and " + quote_name(ldr_path) + " are " + size(hdr.width(), hdr.height()) +
                         ", smaller than TMQI's 11x11 window");
}

// The LDR argument's code values: an 8-bit PNG straight from the file (read_8bit_codes: no
// float image), anything else through the ordinary reader and ldr_codes.
std::vector<std::uint8_t> load_ldr(const std::string& path, const ReadOptions& options,
                                   std::string_view program, int& width, int& height) {
    if (path != "-") {
        if (std::optional<LdrCodes> direct = read_8bit_codes(path, options)) {
            for (const std::string& w : direct->warnings) warn(program, w);
            width = direct->width, height = direct->height;
            return std::move(direct->rgb);
        }
    }
    const LoadedImage ldr = load(path, options, program);
    width = ldr.image.width(), height = ldr.image.height();
    return ldr_codes(ldr, path);
}

}  // namespace

int run_score(std::span<char* const> args) {
    constexpr std::string_view program = "hdrtone score";
    return guarded(program, [&] {
        if (wants_help(args)) {
            std::cout
                << "usage: hdrtone score HDR LDR [--map FILE] [--verbose]\n\n"
                   "TMQI (Yeganeh & Wang 2013) of the 8-bit tone-mapped image LDR against its HDR "
                   "source:\nQ (overall), S (structural fidelity), N (statistical naturalness), "
                   "all "
                   "in [0, 1],\nhigher is better. Both may be in any format hdrtone reads; LDR "
                   "must "
                   "be 8-bit\n(PNG, BMP, netpbm with colour resolution 255). --input-encoding "
                   "applies to HDR only:\nLDR is always scored on its code values.\n\noptions:\n"
                << options_help(score_specs) << options_help(input_options());
            return 0;
        }
        ParamValues values = default_values(score_specs);
        values.merge(default_values(input_options()));
        std::array<OptionGroup, 2> groups{
            {{"", score_specs, &values}, {"", input_options(), &values}}};
        auto positional = parse_args(args, groups);
        expect_positional(program, positional, 2, "HDR LDR [--map FILE] [--verbose]");
        const std::string& hdr_path = positional[0];
        const std::string& ldr_path = positional[1];
        const std::string map_path = values.text("map");
        const WriteOptions map_options{.range = Range::ldr};
        if (!map_path.empty()) {
            check_output(map_path, map_options, values, "");
            const std::string outputs[] = {map_path};
            check_outputs(positional, outputs, values.flag("force"));
        }
        // The map is one float per pixel besides the two images and TMQI's planes.
        const ReadOptions hdr_options = read_options(values, convert_bytes_per_pixel + 64);
        ReadOptions ldr_options = hdr_options;
        ldr_options.input_encoding = InputEncoding::linear;  // code values, as TMQI reads them
        int ldr_width = 0, ldr_height = 0;
        const std::vector<std::uint8_t> codes =
            load_ldr(ldr_path, ldr_options, program, ldr_width, ldr_height);
        const LoadedImage hdr = load(hdr_path, hdr_options, program);
        check_pair(hdr.image, hdr_path, ldr_width, ldr_height, ldr_path);
        std::vector<float> map;
        const TmqiResult r = tmqi(hdr.image, codes, map_path.empty() ? nullptr : &map);
        std::cout << "Q " << fixed6(r.q) << "\nS " << fixed6(r.s) << "\nN " << fixed6(r.n) << '\n';
        if (values.flag("verbose")) {
            constexpr std::array<int, 5> cycles{16, 8, 4, 2, 1};
            for (std::size_t f = 0; f < cycles.size(); ++f)
                std::cout << "S_" << cycles[f] << ' '
                          << (f < static_cast<std::size_t>(r.scale_count) ? fixed6(r.s_scales[f])
                                                                          : "unused")
                          << '\n';
        }
        std::cout << std::flush;
        if (!map_path.empty()) {
            Image picture(hdr.image.width(), hdr.image.height(), Image::Uninitialized{});
            const std::span<float> px = picture.values();
            for (std::size_t k = 0; k < map.size(); ++k) {
                const float s = std::clamp(map[k], 0.0f, 1.0f);
                px[3 * k] = px[3 * k + 1] = px[3 * k + 2] = s;
            }
            save(map_path, picture, map_options, values, hdr_path, program);
        }
        return 0;
    });
}

namespace {

struct Ranked {
    const OperatorSpec* op;
    TmqiResult score;
    double seconds;  // tone mapping alone, exposure to encoding
};

}  // namespace

int run_rank(std::span<char* const> args) {
    constexpr std::string_view program = "hdrtone rank";
    return guarded(program, [&] {
        if (wants_help(args)) {
            std::cout
                << "usage: hdrtone rank HDR [--ops a,b,...] [--out-dir DIR]\n\n"
                   "Tone-maps HDR with every operator (or those of --ops) at its defaults (8-bit, "
                   "sRGB for\ndisplay-linear operators), scores each result with TMQI and prints "
                   "them sorted by Q\n(highest first) with S, N and the tone-mapping time.\n\n"
                   "options:\n"
                << options_help(rank_specs) << options_help(input_options());
            return 0;
        }
        ParamValues values = default_values(rank_specs);
        values.merge(default_values(input_options()));
        std::array<OptionGroup, 2> groups{
            {{"", rank_specs, &values}, {"", input_options(), &values}}};
        auto positional = parse_args(args, groups);
        expect_positional(program, positional, 1, "HDR [--ops a,b,...] [--out-dir DIR]");
        const std::vector<const OperatorSpec*> ops = operator_list(values.text("ops"));
        const std::filesystem::path out_dir = values.text("out-dir");
        std::vector<std::string> outputs;
        const WriteOptions png_options{.range = Range::ldr};
        if (!out_dir.empty()) {
            for (const OperatorSpec* op : ops)
                outputs.push_back((out_dir / (std::string(op->name) + ".png")).string());
            check_outputs(std::span(&positional[0], 1), outputs, values.flag("force"));
        }
        std::uint64_t memory = 0;
        for (const OperatorSpec* op : ops) memory = std::max(memory, tone_map_bytes_per_pixel(*op));
        const LoadedImage in =
            load(positional[0], read_options(values, memory + convert_bytes_per_pixel), program);
        if (in.image.width() < 11 || in.image.height() < 11)
            throw UsageError(quote_name(positional[0]) + " is smaller than TMQI's 11x11 window");
        if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
        // TMQI reads finite HDR values; the operators see invalid values as 0, so does the score.
        Image hdr = in.image;
        std::uint64_t invalid = 0;
        for (float& v : hdr.values()) {
            if (!std::isfinite(v) || v < 0) ++invalid, v = finite_non_negative(v);
        }
        if (invalid > 0)
            warn(program, quote_name(positional[0]) + ": " + std::to_string(invalid) +
                              " NaN, infinite or negative values were treated as 0");
        std::vector<Ranked> rows;
        for (std::size_t i = 0; i < ops.size(); ++i) {
            const OperatorSpec& op = *ops[i];
            const auto t0 = std::chrono::steady_clock::now();
            Image result = tone_map(op, hdr, default_values(op));
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            rows.push_back({&op, tmqi(hdr, quantise_8bit(result)), seconds});
            if (!out_dir.empty())
                save(outputs[i], result, png_options, values, positional[0], program);
        }
        std::stable_sort(rows.begin(), rows.end(),
                         [](const Ranked& a, const Ranked& b) { return a.score.q > b.score.q; });
        char line[160];
        std::snprintf(line, sizeof line, "%-4s %-18s %-8s %-8s %-8s %s\n", "rank", "operator", "Q",
                      "S", "N", "time");
        std::cout << line;
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const Ranked& r = rows[i];
            std::snprintf(line, sizeof line, "%-4zu %-18s %.6f %.6f %.6f %.3f s\n", i + 1,
                          std::string(r.op->name).c_str(), r.score.q, r.score.s, r.score.n,
                          r.seconds);
            std::cout << line;
        }
        return 0;
    });
}

}  // namespace hdrtone::cli
