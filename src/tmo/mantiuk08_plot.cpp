// SPDX-License-Identifier: MIT
// Showing what Mantiuk 2008 decided: the tone curve as a text table and drawn into an Image
// (a small rasteriser: grid, axes with tick labels in a 3x5 pixel font, the curve as an
// anti-aliased thick line). The plot is an ordinary image, written by whatever writer the
// output name selects.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "hdrtone/tmo/mantiuk08.hpp"

namespace hdrtone::tmo {

std::string tone_curve_table(const ToneCurve& curve, const DisplayModel& display) {
    std::string out =
        "# Mantiuk08 tone curve: " + std::to_string(curve.iterations) + " iterations\n";
    out += "# log10_scene  log10_display  display_cd_m2  pixel_value  colour_exponent\n";
    char line[128];
    for (int i = curve.first_used;
         i <= curve.last_used && i < static_cast<int>(curve.log_scene.size()); ++i) {
        const double l = std::pow(10.0, curve.log_display[i]);
        std::snprintf(line, sizeof line, "%12.2f  %13.5f  %13.5g  %11.6f  %15.5f\n",
                      curve.log_scene[i], curve.log_display[i], l, display.pixel_value(l),
                      curve.saturation[i]);
        out += line;
    }
    return out;
}

namespace {

using Colour = std::array<float, 3>;
constexpr Colour grid_colour{0.85f, 0.85f, 0.85f}, axis_colour{0, 0, 0},
    range_colour{0.6f, 0.6f, 0.6f}, curve_colour{0.05f, 0.25f, 0.8f};

// 3x5 glyphs for "0123456789-", one row of 3 bits per entry, top row first.
constexpr std::array<std::array<unsigned char, 5>, 11> glyphs{{
    {7, 5, 5, 5, 7},
    {2, 6, 2, 2, 7},
    {7, 1, 7, 4, 7},
    {7, 1, 7, 1, 7},
    {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7},
    {7, 4, 7, 5, 7},
    {7, 1, 1, 1, 1},
    {7, 5, 7, 5, 7},
    {7, 5, 7, 1, 7},
    {0, 0, 7, 0, 0},
}};

class Canvas {
  public:
    explicit Canvas(Image& image) : image_(image) {}

    // Blends `colour` into pixel (x, y) with coverage a.
    void blend(int x, int y, const Colour& colour, float a) {
        if (x < 0 || y < 0 || x >= image_.width() || y >= image_.height() || a <= 0) return;
        auto p = image_.at(x, y);
        a = std::min(a, 1.0f);
        for (int c = 0; c < 3; ++c) p[c] = p[c] * (1 - a) + colour[c] * a;
    }
    void hline(int x0, int x1, int y, const Colour& c) {
        for (int x = x0; x <= x1; ++x) blend(x, y, c, 1);
    }
    void vline(int x, int y0, int y1, const Colour& c) {
        for (int y = y0; y <= y1; ++y) blend(x, y, c, 1);
    }
    // A line of the given width with anti-aliased edges (distance to the segment, per pixel).
    void line(double x0, double y0, double x1, double y1, double width, const Colour& c) {
        const double r = width / 2;
        const int xa = static_cast<int>(std::floor(std::min(x0, x1) - r - 1));
        const int xb = static_cast<int>(std::ceil(std::max(x0, x1) + r + 1));
        const int ya = static_cast<int>(std::floor(std::min(y0, y1) - r - 1));
        const int yb = static_cast<int>(std::ceil(std::max(y0, y1) + r + 1));
        const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
        for (int y = ya; y <= yb; ++y)
            for (int x = xa; x <= xb; ++x) {
                const double t =
                    len2 > 0 ? std::clamp(((x - x0) * dx + (y - y0) * dy) / len2, 0.0, 1.0) : 0.0;
                const double ex = x - (x0 + t * dx), ey = y - (y0 + t * dy);
                const double dist = std::sqrt(ex * ex + ey * ey);
                const float cover = static_cast<float>(std::clamp(r + 0.5 - dist, 0.0, 1.0));
                blend(x, y, c, cover);
            }
    }
    // Text of digits and '-' with its top-left corner at (x, y), pixels scaled by `scale`.
    void text(int x, int y, const std::string& s, int scale, const Colour& c) {
        for (char ch : s) {
            const int g = ch == '-' ? 10 : (ch >= '0' && ch <= '9' ? ch - '0' : -1);
            if (g >= 0)
                for (int row = 0; row < 5; ++row)
                    for (int col = 0; col < 3; ++col)
                        if (glyphs[g][row] & (4 >> col))
                            for (int sy = 0; sy < scale; ++sy)
                                for (int sx = 0; sx < scale; ++sx)
                                    blend(x + col * scale + sx, y + row * scale + sy, c, 1);
            x += 4 * scale;
        }
    }
    static int text_width(const std::string& s, int scale) {
        return static_cast<int>(s.size()) * 4 * scale - scale;
    }

  private:
    Image& image_;
};

}  // namespace

Image plot_tone_curve(const ToneCurve& curve, const DisplayModel& display, int width, int height) {
    width = std::max(width, 160);
    height = std::max(height, 120);
    Image image(width, height);
    for (float& v : image.values()) v = 1;
    Canvas canvas(image);

    // Data ranges, in whole log10 units around the used part of the curve and the display.
    const int first = std::max(curve.first_used, 0);
    const int last = std::min(curve.last_used, static_cast<int>(curve.log_scene.size()) - 1);
    const double log_black = std::log10(display.min_luminance());
    const double log_peak = std::log10(display.max_luminance());
    const double x_lo = std::floor(curve.log_scene[first]),
                 x_hi = std::max(std::ceil(curve.log_scene[last]), x_lo + 1);
    const double y_lo = std::floor(log_black), y_hi = std::max(std::ceil(log_peak), y_lo + 1);

    const int scale = height >= 360 ? 2 : 1;
    const int left = 12 * scale + 10, bottom = 5 * scale + 12, margin = 10;
    const int px0 = left, px1 = width - margin, py0 = margin, py1 = height - bottom;
    auto to_x = [&](double x) { return px0 + (x - x_lo) / (x_hi - x_lo) * (px1 - px0); };
    auto to_y = [&](double y) { return py1 - (y - y_lo) / (y_hi - y_lo) * (py1 - py0); };

    for (double x = x_lo; x <= x_hi + 1e-9; x += 1) {
        const int px = static_cast<int>(std::lround(to_x(x)));
        canvas.vline(px, py0, py1, grid_colour);
        const std::string label = std::to_string(static_cast<int>(x));
        canvas.text(px - Canvas::text_width(label, scale) / 2, py1 + 6, label, scale, axis_colour);
    }
    for (double y = y_lo; y <= y_hi + 1e-9; y += 1) {
        const int py = static_cast<int>(std::lround(to_y(y)));
        canvas.hline(px0, px1, py, grid_colour);
        const std::string label = std::to_string(static_cast<int>(y));
        canvas.text(px0 - 6 - Canvas::text_width(label, scale), py - 5 * scale / 2, label, scale,
                    axis_colour);
    }
    // The display's range: the curve must stay between these two lines.
    for (double y : {log_black, log_peak}) {
        const int py = static_cast<int>(std::lround(to_y(y)));
        for (int x = px0; x <= px1; x += 6) canvas.hline(x, std::min(x + 3, px1), py, range_colour);
    }
    canvas.hline(px0, px1, py1, axis_colour);
    canvas.vline(px0, py0, py1, axis_colour);

    const double line_width = 1.5 * scale;
    for (int i = first; i < last; ++i)
        canvas.line(to_x(curve.log_scene[i]), to_y(curve.log_display[i]),
                    to_x(curve.log_scene[i + 1]), to_y(curve.log_display[i + 1]), line_width,
                    curve_colour);
    return image;
}

}  // namespace hdrtone::tmo
