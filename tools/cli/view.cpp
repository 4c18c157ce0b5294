// SPDX-License-Identifier: MIT
// hdrtone view IN OUT.html: one self-contained HTML file that shows an HDR image with WebGL2,
// running the registry's pointwise and global operators live (one GLSL file per operator under
// tools/view/shaders), with the operators' parameters, defaults and ranges written into the
// page from the registry. The page makes no network request: its script, style and shaders
// are inline, and the pixels are half floats, byte-shuffled, zlib-compressed (src/io/deflate)
// and base64-encoded in chunks after the script, inflated by DecompressionStream('deflate') as
// the parser reaches them.
//
// The statistics the operators need (log-averages with each operator's own offset, maxima,
// means, percentiles) are computed here with the library's functions at EV 0 and written as
// numbers; the page scales them for other exposures (maxima, means and percentiles scale
// exactly by 2^EV) and recomputes only the log-averages, whose offset does not scale. mantiuk08's
// contrast counts of every band are embedded too: the page solves its tone curve from them for
// the current parameters (tools/view/js/mantiuk08.js).

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <system_error>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/preset.hpp"
#include "cli/help.hpp"
#include "cli/view_assets.hpp"
#include "hdrtone/color.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/stats.hpp"
#include "hdrtone/tmo/ferwerda96.hpp"
#include "hdrtone/tmo/mantiuk08.hpp"
#include "hdrtone/tmo/mai11.hpp"
#include "hdrtone/tmo/pattanaik00.hpp"
#include "hdrtone/tmo/reinhard02.hpp"
#include "hdrtone/tmo/vanhateren06.hpp"
#include "io/deflate.hpp"
#include "io/encode.hpp"
#include "io/half.hpp"
#include "core/qp.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/luminance_stats.hpp"
#include "tmo/mantiuk08_view_stats.hpp"

namespace hdrtone::cli {

namespace {

constexpr std::array<ParamSpec, 4> view_specs{{
    {.name = "title", .type = ParamType::text, .help = "title of the page", .auto_default = "IN's file name",
     .text_syntax = "TEXT"},
    {.name = "compare", .type = ParamType::text,
     .help = "a second image of the same size, for A/B comparison (split wipe and toggle)",
     .auto_default = "none", .text_syntax = "IN2"},
    {.name = "bake", .type = ParamType::text,
     .help = "operators rendered by hdrtone now, at their defaults, and shown as they are (local ones)",
     .auto_default = "none", .text_syntax = "OP,OP,..."},
    {.name = "force", .type = ParamType::flag, .help = "allow OUT to be IN"},
}};

// Pointwise and global operators the page has no shader for, and why: they are not offered
// live. tests/tools/view_cli_test.cpp checks that every pointwise or global operator of the
// registry has a shader or is listed here.
struct BakedOnly {
    std::string_view name, reason;
};
// (None at present: mantiuk08's tone curve is solved in the page from the statistics below.)
constexpr std::array<BakedOnly, 0> baked_only{};

// The log-average offsets (delta of exp(mean(ln(delta + L)))) of the operators with a
// log-average, as their sources define them (src/tmo/<operator>.cpp), and the factor the
// operator multiplies its input by first (pattanaik00's and ferwerda96's default
// --luminance-scale, cd/m^2 per unit): the statistics are of the input times it.
struct LogDelta {
    std::string_view op;
    double delta;
    float scale = 1.0f;
};
constexpr std::array log_deltas{LogDelta{"reinhard02", 1e-5}, LogDelta{"drago03", 1e-4},
                                LogDelta{"reinhard05", 2.3e-5},
                                LogDelta{"pattanaik00", 1e-4, tmo::Pattanaik00Params{}.luminance_scale},
                                LogDelta{"ferwerda96", 1e-4, tmo::Ferwerda96Params{}.luminance_scale}};

// The shortest text that reads back as v (null for infinities and NaN, which JSON lacks).
std::string number(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return ec == std::errc() ? std::string(buf, end) : "null";
}

// A parameter's default or bound: the registry's defaults come from float members, so a value
// that is a float is written as the shortest float (0.18, not 0.18000000715255737); the page
// rounds parameters to float (Math.fround) as the operators' structs do.
std::string param_number(double v) {
    const auto f = static_cast<float>(v);
    if (!std::isfinite(v) || static_cast<double>(f) != v) return number(v);
    char buf[32];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, f);
    return ec == std::errc() ? std::string(buf, end) : number(v);
}

std::string json_string(std::string_view s) {
    std::string out = "\"";
    for (char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += ch;
        } else if (c < 0x20 || c == '<' || c == '>' || c == '&') {
            // < > & escaped too, so that no text closes the <script> element holding the JSON.
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else {
            out += ch;
        }
    }
    return out + '"';
}

std::string_view type_name(ParamType t) {
    switch (t) {
        case ParamType::real: return "real";
        case ParamType::integer: return "integer";
        case ParamType::flag: return "flag";
        case ParamType::choice: return "choice";
        case ParamType::text: return "text";
    }
    return "real";
}

std::string param_json(const ParamSpec& p) {
    std::string s = "{\"name\":" + json_string(p.name) + ",\"type\":\"" + std::string(type_name(p.type)) +
                    "\",\"help\":" + json_string(p.help) + ",\"unit\":" + json_string(p.unit) +
                    ",\"default\":" + param_number(p.default_value) + ",\"auto\":" + json_string(p.auto_default) +
                    ",\"min\":" + param_number(p.min) + ",\"max\":" + param_number(p.max) +
                    ",\"min_exclusive\":" + (p.min_exclusive ? "true" : "false") +
                    ",\"max_exclusive\":" + (p.max_exclusive ? "true" : "false") +
                    ",\"allow_infinity\":" + (p.allow_infinity ? "true" : "false") +
                    ",\"local_only\":" + (p.local_only ? "true" : "false") +
                    ",\"default_choice\":" + json_string(p.default_choice) +
                    ",\"range\":" + json_string(describe_range(p)) + ",\"choices\":[";
    for (std::size_t i = 0; i < p.choices.size(); ++i) s += (i ? "," : "") + json_string(p.choices[i]);
    return s + "]}";
}

const view_assets::Shader* find_shader(std::string_view name) {
    for (const auto& s : view_assets::shaders)
        if (s.name == name) return &s;
    return nullptr;
}

std::string operators_json() {
    std::string s = "[";
    bool first = true;
    for (const OperatorSpec* op : operators()) {
        const bool live = op->scope != Scope::local && find_shader(op->name);
        std::string_view why = op->scope == Scope::local ? "a local operator (neighbourhoods, solvers)" : "";
        for (const BakedOnly& b : baked_only)
            if (b.name == op->name) why = b.reason;
        if (!live && why.empty()) why = "no shader";
        s += first ? "" : ",";
        first = false;
        s += "{\"name\":" + json_string(op->name) + ",\"summary\":" + json_string(op->summary) +
             ",\"output\":" + json_string(output_kind_name(op->output)) + ",\"scope\":" +
             json_string(scope_name(op->scope)) + ",\"local_switch\":" + json_string(op->local_switch) +
             ",\"live\":" + (live ? "true" : "false") + ",\"baked_only\":" + json_string(live ? "" : why) +
             ",\"params\":[";
        bool first_param = true;
        for (auto list : {op->params, pipeline_params(*op)})
            for (const ParamSpec& p : list) {
                s += (first_param ? "" : ",") + param_json(p);
                first_param = false;
            }
        s += "]}";
    }
    return s + "]";
}

// The value at fraction q of the sorted positive luminances, as reinhard02_estimate_key takes it.
double percentile(std::vector<float>& positive, double q) {
    if (positive.empty()) return 0;
    const auto k = static_cast<std::size_t>(q * static_cast<double>(positive.size() - 1));
    std::nth_element(positive.begin(), positive.begin() + static_cast<long>(k), positive.end());
    return positive[k];
}

// `image` times `k`, in float as the operators scale their input (v * k).
Image scaled(Image image, float k) {
    for (float& v : image.values()) v *= k;
    return image;
}

// mantiuk08's contrast counts C(x, g, f) of every band (tmo/mantiuk08_view_stats.hpp), at EV 0,
// paper statistics: per band the node range [x0, x1] holding every non-zero count, then the
// counts of that range, contrast bin after contrast bin. The page solves the curve from them for
// the current parameters (tools/view/js/mantiuk08.js); at other exposures and with
// --pfstmo-statistics it computes them itself.
std::string mantiuk08_json(const Image& image) {
    namespace m08 = tmo::m08;
    const m08::ConditionalDensity c = m08::conditional_density_all_bands(image, false);
    std::string s = "{\"bands\":[";
    for (int f = 0; f < c.bands; ++f) {
        int x0 = m08::node_count, x1 = -1;
        for (int g = 0; g < m08::contrast_bins; ++g)
            for (int x = 0; x < m08::node_count; ++x)
                if (c.at(x, g, f) != 0) x0 = std::min(x0, x), x1 = std::max(x1, x);
        if (x1 < 0) x0 = 0;
        s += std::string(f ? "," : "") + "{\"x0\":" + std::to_string(x0) + ",\"x1\":" + std::to_string(x1) + ",\"c\":[";
        bool first = true;
        for (int g = 0; g < m08::contrast_bins; ++g)
            for (int x = x0; x <= x1; ++x) {
                s += (first ? "" : ",") + number(c.at(x, g, f));
                first = false;
            }
        s += "]}";
    }
    return s + "]}";
}

// The constants of mantiuk08's model (tmo/mantiuk08_model.hpp) and its display presets, for the
// page's statistics, curve and shader.
std::string mantiuk08_constants() {
    namespace m08 = tmo::m08;
    std::string s = "{\"log_min\":" + number(m08::log_min) + ",\"node_step\":" + number(m08::node_step) +
                    ",\"node_count\":" + std::to_string(m08::node_count) + ",\"contrast_max\":" +
                    number(m08::contrast_max) + ",\"contrast_bins\":" + std::to_string(m08::contrast_bins) +
                    ",\"contrast_centre\":" + std::to_string(m08::contrast_centre) +
                    ",\"discrimination_threshold\":" + number(m08::discrimination_threshold) +
                    ",\"luminance_floor\":" + number(m08::luminance_floor) + ",\"luminance_ceiling\":" +
                    number(m08::luminance_ceiling) + ",\"max_bands\":" + std::to_string(m08::max_band_count()) +
                    ",\"qp_max_iterations\":" + std::to_string(qp::Options{}.max_iterations) +
                    ",\"qp_tolerance\":" + number(qp::Options{}.tolerance) + ",\"displays\":{";
    bool first = true;
    for (std::string_view name : tmo::display_preset_names()) {
        const tmo::DisplayModel d = tmo::display_preset(name);
        s += (first ? "" : ",") + json_string(name) + ":{\"gamma\":" + number(d.gamma) + ",\"peak\":" +
             number(d.peak) + ",\"black\":" + number(d.black) + ",\"reflectivity\":" + number(d.reflectivity) +
             ",\"ambient\":" + number(d.ambient) + "}";
        first = false;
    }
    return s + "}}";
}

// The statistics of `image` (already cleaned: finite values >= 0) at EV 0.
std::string stats_json(const Image& image) {
    std::string s = "{\"max_value\":" + number(max_value(image)) + ",\"min_value\":" + number(min_value(image)) +
                    ",\"max_luminance\":" + number(tmo::max_luminance(image));
    const std::vector<float> lum = luminance_plane(image);
    std::array<double, 3> mean{};
    for (std::size_t i = 0; i < image.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c) mean[c] += image.values().data()[3 * i + c];
    for (double& m : mean) m /= static_cast<double>(std::max<std::size_t>(1, image.pixel_count()));
    s += ",\"channel_mean\":[" + number(mean[0]) + "," + number(mean[1]) + "," + number(mean[2]) + "]";
    std::vector<float> positive;
    for (float l : lum)
        if (l > 0.0f) positive.push_back(l);
    const double p01 = percentile(positive, 0.01);
    s += ",\"p01\":" + number(p01) + ",\"p99\":" + number(percentile(positive, 0.99));
    // The page's histogram of log2 luminance (positive pixels), from 2 stops below the 1st
    // percentile to 1 stop above the largest luminance.
    constexpr int bins = 128;
    const double max_l = tmo::max_luminance(image);
    const double lo = (p01 > 0 ? std::log2(p01) : -10.0) - 2.0;
    const double hi = std::max((max_l > 0 ? std::log2(max_l) : 0.0) + 1.0, lo + 1.0);
    std::array<std::uint64_t, bins> counts{};
    for (float l : positive) {
        const double b = std::floor((std::log2(l) - lo) / (hi - lo) * bins);
        ++counts[static_cast<std::size_t>(std::clamp(b, 0.0, bins - 1.0))];
    }
    s += ",\"histogram\":{\"lo\":" + number(lo) + ",\"hi\":" + number(hi) + ",\"bins\":[";
    for (int i = 0; i < bins; ++i) s += (i ? "," : "") + std::to_string(counts[i]);
    s += "]}";
    // mai11's curve (its nodes, from the operator's own histogram and curve functions) and the
    // bins, from which the page rebuilds it at other exposures.
    const tmo::Mai11Curve curve = tmo::mai11_curve(tmo::mai11_histogram(image));
    s += ",\"mai11\":{\"log_min\":" + number(tmo::Mai11Curve::log_min) + ",\"delta\":" +
         number(tmo::Mai11Curve::delta) + ",\"bins\":" + std::to_string(tmo::Mai11Curve::bins) +
         ",\"floor\":" + param_number(tmo::Mai11Curve::floor_value) + ",\"nodes\":[";
    for (std::size_t i = 0; i < curve.nodes.size(); ++i) s += (i ? "," : "") + param_number(curve.nodes[i]);
    s += "]}";
    s += ",\"log\":{";
    for (std::size_t i = 0; i < log_deltas.size(); ++i) {
        const float k = log_deltas[i].scale;
        const double delta = log_deltas[i].delta;
        const tmo::LuminanceStats st = k == 1.0f ? tmo::luminance_stats(image, delta)
                                                 : tmo::luminance_stats(scaled(image, k), delta);
        s += (i ? "," : "") + json_string(log_deltas[i].op) + ":{\"delta\":" + number(log_deltas[i].delta) +
             ",\"scale\":" + param_number(k) +
             ",\"log_average\":" + number(st.log_average) + ",\"max\":" + number(st.max) +
             ",\"min_positive\":" + number(st.min_positive) + ",\"mean\":" + number(st.mean) + "}";
        if (log_deltas[i].op == "reinhard02")
            s += std::string(",\"reinhard02_auto_key\":") +
                 number(tmo::reinhard02_estimate_key(lum, st.log_average));
    }
    s += "}";
    return s + ",\"mantiuk08\":" + mantiuk08_json(image) + "}";
}

// Rows per band of the embedded data: a multiple of 4, so that the page un-shuffles whole
// 32-bit words (tools/view/js/data.js).
constexpr int band_rows = 64;

// Half floats (the largest finite half for anything above it), band of rows after band of
// rows, and in each band the high bytes of every sample first and the low bytes after: the high
// bytes (sign, exponent, top of the mantissa) repeat a lot and deflate far better on their own,
// and the page turns each band into half floats and uploads it as soon as it is inflated.
std::vector<unsigned char> shuffled_halves(const Image& image) {
    std::vector<unsigned char> out(6 * image.pixel_count());
    const float* v = image.values().data();
    const std::size_t row = 3 * static_cast<std::size_t>(image.width());
    for (int y0 = 0; y0 < image.height(); y0 += band_rows) {
        const std::size_t first = y0 * row, n = std::min(band_rows, image.height() - y0) * row;
        unsigned char* band = out.data() + 2 * first;
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint16_t h = io::float_to_half(std::min(v[first + i], 65504.0f));
            band[i] = static_cast<unsigned char>(h >> 8);
            band[n + i] = static_cast<unsigned char>(h & 0xff);
        }
    }
    return out;
}

std::string base64(std::span<const unsigned char> in) {
    static constexpr char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((in.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        const unsigned v = in[i] << 16 | in[i + 1] << 8 | in[i + 2];
        for (int k = 18; k >= 0; k -= 6) out += table[(v >> k) & 63];
    }
    if (i < in.size()) {
        const unsigned v = in[i] << 16 | (i + 1 < in.size() ? in[i + 1] << 8 : 0);
        out += table[(v >> 18) & 63];
        out += table[(v >> 12) & 63];
        out += i + 1 < in.size() ? table[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

// Operators see NaN, infinities and negative values as 0 (tone_map's rule): cleaned once here.
Image cleaned(Image image) {
    for (float& v : image.values()) v = finite_non_negative(v);
    return image;
}

struct Embedded {
    std::string name, stats, data;
};

Embedded embed(const std::string& path, const Image& image) {
    const std::vector<unsigned char> z = io::zlib_compress(shuffled_halves(image));
    return {std::filesystem::path(path).filename().string(), stats_json(image), base64(z)};
}

// `op` run by tone_map at its defaults, as 8-bit RGB codes quantised as the PNG writer does,
// compressed and base64-encoded like the HDR data.
std::string baked(const OperatorSpec& op, const Image& image) {
    const Image result = tone_map(op, image, default_values(op));
    std::vector<unsigned char> codes(3 * result.pixel_count());
    const auto v = result.values();
    for (std::size_t i = 0; i < codes.size(); ++i) codes[i] = static_cast<unsigned char>(io::quantise(v[i], 255));
    return base64(io::zlib_compress(codes));
}

std::vector<const OperatorSpec*> bake_list(std::string_view text) {
    std::vector<const OperatorSpec*> ops;
    while (!text.empty()) {
        const std::size_t comma = text.find(',');
        const std::string_view name = text.substr(0, comma);
        const OperatorSpec* op = find_operator(name);
        if (!op) throw UsageError("--bake: unknown operator \"" + std::string(name) + "\" (see hdrtone list)");
        ops.push_back(op);
        text = comma == std::string_view::npos ? std::string_view() : text.substr(comma + 1);
    }
    return ops;
}

// The base64 text of one zlib stream in chunks, each followed by a call that hands it to the
// page's inflater (tools/view/js/data.js, hdrtoneFeed): the page decodes and inflates a chunk
// while the parser reads the next. Chunks are whole groups of 4 characters (3 bytes).
std::string data_scripts(const std::string& stream, std::string_view base64_text) {
    constexpr std::size_t chunk = std::size_t{1} << 19;
    std::string out;
    for (std::size_t at = 0; at < base64_text.size() || at == 0; at += chunk) {
        const bool last = at + chunk >= base64_text.size();
        out += "<script type=\"application/octet-stream\" class=\"" + stream + "\">";
        out += base64_text.substr(at, chunk);
        out += "</script><script>hdrtoneFeed(\"" + stream + "\"," + (last ? "true" : "false") + ")</script>\n";
    }
    return out;
}

void replace_all(std::string& s, std::string_view from, std::string_view to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
}

}  // namespace

int run_view(std::span<char* const> args) {
    constexpr std::string_view program = "hdrtone view";
    return guarded(program, [&] {
        if (wants_help(args)) {
            std::cout << "usage: hdrtone view IN OUT.html [options]\n\nWrites one self-contained HTML file "
                         "(no network access) that shows IN with WebGL2:\nexposure, every pointwise and "
                         "global operator with its parameters, --encode,\nzoom and pan, a pixel probe; the "
                         "state is in the URL fragment\n(#op=reinhard02&key=0.18&ev=0&zoom=1&x=0&y=0&ui=0).\n\n"
                         "options:\n"
                      << options_help(view_specs) << options_help(input_options());
            return 0;
        }
        ParamValues view_values = default_values(view_specs);
        ParamValues in_values = default_values(input_options());
        std::array<OptionGroup, 2> groups{{{"", view_specs, &view_values}, {"", input_options(), &in_values}}};
        auto positional = parse_args(args, groups);
        expect_positional(program, positional, 2, "IN OUT.html [--compare IN2] [--title T]");
        const std::string& in_path = positional[0];
        const std::string& out_path = positional[1];
        const std::string compare_path = view_values.text("compare");
        std::vector<std::string> inputs{in_path};
        if (!compare_path.empty()) inputs.push_back(compare_path);
        check_outputs(inputs, std::span<const std::string>(&out_path, 1), view_values.flag("force"));

        const std::vector<const OperatorSpec*> bake = bake_list(view_values.text("bake"));
        const ReadOptions options = read_options(in_values, 12 + 8 + 6);
        const Image image = cleaned(std::move(load(in_path, options, program).image));
        std::vector<Embedded> images{embed(in_path, image)};
        if (!compare_path.empty()) {
            const Image other = cleaned(std::move(load(compare_path, options, program).image));
            if (other.width() != image.width() || other.height() != image.height())
                throw UsageError("--compare " + compare_path + " is " + std::to_string(other.width()) + "x" +
                                 std::to_string(other.height()) + ", IN is " + std::to_string(image.width()) +
                                 "x" + std::to_string(image.height()) + " (the sizes must be equal)");
            images.push_back(embed(compare_path, other));
        }

        std::string title = view_values.text("title");
        if (title.empty()) title = images[0].name;
        std::string config = "{\"title\":" + json_string(title) + ",\"width\":" + std::to_string(image.width()) +
                             ",\"height\":" + std::to_string(image.height()) + ",\"operators\":" +
                             operators_json() +
                             // The constants of the model that the shaders take from the library.
                             ",\"constants\":{\"vanhateren06\":{\"u_a_c\":" + number(tmo::vanhateren06_a_c) +
                             ",\"u_c_beta\":" + number(tmo::vanhateren06_c_beta) + ",\"u_k_beta\":" +
                             number(tmo::vanhateren06_k_beta) + ",\"u_x_max\":" +
                             number(tmo::vanhateren06_outer_segment(0.0)) + "},\"mantiuk08\":" +
                             mantiuk08_constants() + "},\"shaders\":{";
        for (std::size_t i = 0; i < view_assets::shaders.size(); ++i)
            config += (i ? "," : "") + json_string(view_assets::shaders[i].name) + ":" +
                      json_string(view_assets::shaders[i].source);
        config += "},\"images\":[";
        for (std::size_t i = 0; i < images.size(); ++i)
            config += (i ? "," : "") + std::string("{\"name\":") + json_string(images[i].name) +
                      ",\"band_rows\":" + std::to_string(band_rows) + ",\"stats\":" + images[i].stats + "}";
        config += "],\"baked\":[";
        std::string data;
        for (std::size_t i = 0; i < images.size(); ++i) data += data_scripts("hdrtone-data-" + std::to_string(i), images[i].data);
        for (std::size_t i = 0; i < bake.size(); ++i) {
            config += (i ? "," : "") + json_string(bake[i]->name);
            data += data_scripts("hdrtone-baked-" + std::to_string(i), baked(*bake[i], image));
        }
        config += "]}";

        std::string page(view_assets::page);
        std::string html_title;
        for (char ch : title) {
            if (ch == '<') html_title += "&lt;";
            else if (ch == '>') html_title += "&gt;";
            else if (ch == '&') html_title += "&amp;";
            else html_title += ch;
        }
        replace_all(page, "{{TITLE}}", html_title);
        replace_all(page, "{{CONFIG}}", config);
        replace_all(page, "{{SCRIPT}}", view_assets::script);
        replace_all(page, "{{DATA}}", data);
        write_text_file(out_path, page);
        return 0;
    });
}

}  // namespace hdrtone::cli
