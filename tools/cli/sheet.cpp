// SPDX-License-Identifier: MIT
// hdrtone sheet IN OUT: every operator's default result on one contact sheet, each panel
// labelled with the operator's name and its TMQI Q, drawn with our own bitmap font.
//
// The input is area-downscaled to the panel size first, then each operator runs on that small
// image: the work per operator is panel-sized instead of image-sized (bench/sheet.sh measures
// both ways), and the score compares the panel with exactly the HDR image it was made from.
// Local operators then work at the panel's scale (a blur of 8 pixels spans more of the scene),
// so a panel shows what the operator does to an image of that size, as `hdrtone OP` would.

#include "cli/sheet.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/bitmap_font.hpp"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/help.hpp"
#include "hdrtone/color.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"
#include "hdrtone/tmqi.hpp"

namespace hdrtone::cli {

namespace {

// One output sample's input samples: first index, then one weight per index (summing to 1).
struct Taps {
    int first = 0;
    std::vector<double> weights;
};

// Output sample o of `to` covers [o * from, (o + 1) * from) in units of 1 / to input samples;
// input sample i covers [i * to, (i + 1) * to). Integer overlaps, so the weights are exact
// fractions of the covered area (1 / k each for an integer factor k).
std::vector<Taps> area_taps(int from, int to) {
    std::vector<Taps> taps(static_cast<std::size_t>(to));
    for (int o = 0; o < to; ++o) {
        const std::int64_t lo = std::int64_t{o} * from, hi = lo + from;
        const int i0 = static_cast<int>(lo / to), i1 = static_cast<int>((hi - 1) / to);
        Taps& t = taps[static_cast<std::size_t>(o)];
        t.first = i0;
        for (int i = i0; i <= i1; ++i) {
            const std::int64_t overlap = std::min(hi, std::int64_t{i + 1} * to) - std::max(lo, std::int64_t{i} * to);
            t.weights.push_back(static_cast<double>(overlap) / from);
        }
    }
    return taps;
}

constexpr std::array<ParamSpec, 3> sheet_specs{{
    ops_option,
    {.name = "columns", .type = ParamType::integer, .help = "panels per row", .default_value = 4,
     .min = 1, .max = 64},
    {.name = "width",
     .type = ParamType::integer,
     .help = "panel width (the height keeps the input's aspect ratio); at most the input's width",
     .unit = "pixels",
     .default_value = 240,
     .min = 64,
     .max = 4096},
}};

constexpr std::string_view sheet_usage = "IN OUT [--ops a,b,...] [--columns N] [--width W]";

constexpr std::array<float, 3> background{0.12f, 0.12f, 0.12f}, ink{0.95f, 0.95f, 0.95f},
    failed_grey{0.5f, 0.5f, 0.5f};

// Fills a w x h rectangle of `sheet` at (x, y) with one colour.
void fill(Image& sheet, int x, int y, int w, int h, const std::array<float, 3>& colour) {
    for (int py = y; py < y + h; ++py)
        for (int px = x; px < x + w; ++px) {
            auto p = sheet.at(px, py);
            p[0] = colour[0], p[1] = colour[1], p[2] = colour[2];
        }
}

// `text` cut to the characters that fit in `width` pixels at `scale`.
std::string_view fitting(std::string_view text, int width, int scale) {
    const std::size_t fit = static_cast<std::size_t>((width / scale + 1) / glyph_advance);
    return text.substr(0, std::min(text.size(), fit));
}

std::string sheet_help() {
    return "usage: hdrtone sheet " + std::string(sheet_usage) +
           "\n\n"
           "Every operator (or those of --ops) at its defaults on one labelled contact sheet, "
           "written as an\n8-bit image (format by OUT's extension, e.g. .png). IN is first "
           "area-downscaled to the panel\nsize (--width, the height keeping IN's aspect ratio); "
           "each operator then tone-maps that small\nimage exactly as `hdrtone OP` would (sRGB "
           "for display-linear operators). Under each panel:\nthe operator's name and \"TMQI "
           "0.xxx\", the TMQI Q of the panel against the downscaled HDR\nimage it was made "
           "from (the panel's score, not the full-size result's: see hdrtone rank).\nAn operator "
           "that fails (e.g. out of memory) gets a grey panel labelled \"failed\" and a "
           "warning.\nThe sheet has min(N, operators) columns of panels W x H, H = round(W * IN's height / "
           "IN's width);\nwith the font scale s = max(1, W / 200) and gap 4s it is columns * (W + 4s) + "
           "4s wide and\nrows * (H + 23s + 4s) + 4s high.\n\noptions:\n" +
           options_help(sheet_specs) + options_help(input_options()) + options_help(output_options());
}

}  // namespace

Image area_downscale(const Image& image, int width, int height) {
    if (width < 1 || height < 1 || width > image.width() || height > image.height())
        throw std::invalid_argument("area_downscale: the size must be between 1x1 and the image's");
    const std::vector<Taps> xt = area_taps(image.width(), width), yt = area_taps(image.height(), height);
    Image out(width, height, Image::Uninitialized{});
    out.set_kind(image.kind());
    parallel_for_rows(height, width, [&](const RowChunk& chunk) {
        std::vector<double> sum(3 * static_cast<std::size_t>(width));
        for (int y = chunk.y0; y < chunk.y1; ++y) {
            std::fill(sum.begin(), sum.end(), 0.0);
            const Taps& ty = yt[static_cast<std::size_t>(y)];
            for (std::size_t j = 0; j < ty.weights.size(); ++j) {
                const std::span<const float> in = image.row(ty.first + static_cast<int>(j));
                for (int x = 0; x < width; ++x) {
                    const Taps& tx = xt[static_cast<std::size_t>(x)];
                    std::array<double, 3> h{};
                    for (std::size_t i = 0; i < tx.weights.size(); ++i)
                        for (int c = 0; c < 3; ++c)
                            h[c] += tx.weights[i] * in[3 * (static_cast<std::size_t>(tx.first) + i) + c];
                    for (int c = 0; c < 3; ++c) sum[3 * static_cast<std::size_t>(x) + c] += ty.weights[j] * h[c];
                }
            }
            const std::span<float> row = out.row(y);
            for (std::size_t k = 0; k < row.size(); ++k) row[k] = static_cast<float>(sum[k]);
        }
    });
    return out;
}

SheetLayout sheet_layout(int panel_width, int panel_height, int columns, std::size_t panels) {
    SheetLayout l;
    l.panel_width = panel_width;
    l.panel_height = panel_height;
    l.columns = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(columns), std::max<std::size_t>(panels, 1)));
    l.rows = static_cast<int>((std::max<std::size_t>(panels, 1) + l.columns - 1) / l.columns);
    l.scale = std::max(1, panel_width / 200);
    l.gap = 4 * l.scale;
    l.label_height = (2 * line_height + 3) * l.scale;
    return l;
}

int SheetLayout::panel_x(std::size_t i) const {
    return gap + static_cast<int>(i % static_cast<std::size_t>(columns)) * (panel_width + gap);
}
int SheetLayout::panel_y(std::size_t i) const {
    return gap + static_cast<int>(i / static_cast<std::size_t>(columns)) * (panel_height + label_height + gap);
}
int SheetLayout::label_y(std::size_t i, int line) const {
    return panel_y(i) + panel_height + (3 + line * line_height) * scale;
}

int run_sheet(std::span<char* const> args) {
    constexpr std::string_view program = "hdrtone sheet";
    return guarded(program, [&] {
        if (wants_help(args)) {
            std::cout << sheet_help();
            return 0;
        }
        ParamValues values = default_values(sheet_specs);
        values.merge(default_values(input_options()));
        values.merge(default_values(output_options()));
        std::array<OptionGroup, 3> groups{
            {{"", sheet_specs, &values}, {"", input_options(), &values}, {"", output_options(), &values}}};
        const std::vector<std::string> positional = parse_args(args, groups);
        expect_positional(program, positional, 2, sheet_usage);
        const std::string& in_path = positional[0];
        const std::string& out_path = positional[1];
        const std::vector<const OperatorSpec*> ops = operator_list(values.text("ops"));
        const WriteOptions out_options = write_options(values, Range::ldr);
        check_output(out_path, out_options, values, in_path);

        LoadedImage in = load(in_path, read_options(values), program);
        const int width = static_cast<int>(values.number("width"));
        if (width > in.image.width())
            throw UsageError("--width " + std::to_string(width) + " is wider than " + quote_name(in_path) + " (" +
                             std::to_string(in.image.width()) + "x" + std::to_string(in.image.height()) +
                             "); panels are downscaled, never enlarged");
        const int height = std::max(
            1, static_cast<int>(std::lround(static_cast<double>(width) * in.image.height() / in.image.width())));
        if (height < 11)
            throw UsageError(quote_name(in_path) + " gives " + std::to_string(width) + "x" + std::to_string(height) +
                             " panels, lower than TMQI's 11x11 window (use a larger --width)");
        // TMQI reads finite values; the operators see invalid ones as 0, so do the panels.
        std::uint64_t invalid = 0;
        for (float& v : in.image.values())
            if (!std::isfinite(v) || v < 0) ++invalid, v = finite_non_negative(v);
        if (invalid > 0)
            warn(program, quote_name(in_path) + ": " + std::to_string(invalid) +
                              " NaN, infinite or negative values were treated as 0");
        const Image panel_hdr = area_downscale(in.image, width, height);
        in.image = Image();

        const SheetLayout layout = sheet_layout(width, height, static_cast<int>(values.number("columns")), ops.size());
        Image sheet(layout.width(), layout.height(), Image::Uninitialized{});
        fill(sheet, 0, 0, sheet.width(), sheet.height(), background);
        for (std::size_t i = 0; i < ops.size(); ++i) {
            const OperatorSpec& op = *ops[i];
            const int x0 = layout.panel_x(i), y0 = layout.panel_y(i);
            std::string score_text;
            try {
                const std::vector<std::uint8_t> codes = quantise_8bit(tone_map(op, panel_hdr, default_values(op)));
                char buf[32];
                std::snprintf(buf, sizeof buf, "TMQI %.3f", tmqi(panel_hdr, codes).q);
                score_text = buf;
                for (int y = 0; y < height; ++y) {
                    const std::span<float> row = sheet.row(y0 + y);
                    for (std::size_t k = 0; k < 3 * static_cast<std::size_t>(width); ++k)
                        row[3 * static_cast<std::size_t>(x0) + k] =
                            codes[3 * static_cast<std::size_t>(y) * width + k] / 255.0f;
                }
            } catch (const std::exception& e) {
                const std::string why = dynamic_cast<const std::bad_alloc*>(&e) ? "out of memory" : e.what();
                warn(program, quote_name(in_path) + ": " + std::string(op.name) + " failed (" + why +
                                  "); its panel is grey");
                fill(sheet, x0, y0, width, height, failed_grey);
                score_text = "failed";
            }
            draw_text(sheet, x0, layout.label_y(i, 0), fitting(op.name, width, layout.scale), layout.scale, ink);
            draw_text(sheet, x0, layout.label_y(i, 1), fitting(score_text, width, layout.scale), layout.scale, ink);
        }
        sheet.set_kind(ImageKind::display_encoded);
        save(out_path, sheet, out_options, values, in_path, program);
        return 0;
    });
}

}  // namespace hdrtone::cli
