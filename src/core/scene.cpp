// SPDX-License-Identifier: MIT
// The bundled sample scene (see scene.hpp). Values are linear radiance in arbitrary units:
// interior walls about 0.05-0.3, the lamp's bulb 400, the sky 2-10, the sun disc 3000.

#include "hdrtone/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "hdrtone/parallel.hpp"

namespace hdrtone {

namespace {

struct Rgb {
    float r, g, b;
};
Rgb operator*(Rgb c, float k) { return {c.r * k, c.g * k, c.b * k}; }
Rgb operator+(Rgb a, Rgb b) { return {a.r + b.r, a.g + b.g, a.b + b.b}; }

// A small deterministic texture in [0, 1): integer hash of the cell.
float hash_noise(int x, int y) {
    std::uint32_t h = static_cast<std::uint32_t>(x) * 374761393u + static_cast<std::uint32_t>(y) * 668265263u;
    h = (h ^ (h >> 13)) * 1274126177u;
    return static_cast<float>((h ^ (h >> 16)) & 0xffffu) / 65536.0f;
}

float smoothstep(float e0, float e1, float x) {
    float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3 - 2 * t);
}

Rgb shade(float u, float v, float aspect, int px, int py) {
    // Window: u in [0.52, 0.92], v in [0.12, 0.58] (v grows downwards).
    const float wx0 = 0.52f, wx1 = 0.92f, wy0 = 0.12f, wy1 = 0.58f;
    const Rgb lamp_colour{1.0f, 0.72f, 0.42f};
    const float lamp_u = 0.2f, lamp_v = 0.45f;  // bulb position
    const bool in_window = u > wx0 && u < wx1 && v > wy0 && v < wy1;
    if (in_window) {
        // Mullions: a cross of dark bars, 1.2 % of the width.
        const float bar = 0.006f;
        const float mu = (wx0 + wx1) / 2, mv = (wy0 + wy1) / 2;
        if (std::abs(u - mu) < bar || std::abs(v - mv) < bar * aspect) return Rgb{0.012f, 0.010f, 0.009f};
        // Sky: brighter and whiter towards the horizon, a sun disc with a glow.
        const float horizon = 0.5f;
        const float t = std::clamp((v - wy0) / (horizon - wy0), 0.0f, 1.0f);
        Rgb sky = Rgb{0.35f, 0.55f, 1.0f} * (2.0f + 6.0f * t) + Rgb{1.0f, 0.9f, 0.8f} * (2.0f * t * t);
        if (v > horizon) {
            // Distant hills, in shade.
            float hill = 0.6f + 0.4f * hash_noise(px / 3, py / 3);
            return Rgb{0.25f, 0.35f, 0.12f} * hill;
        }
        const float su = 0.80f, sv = 0.22f;
        const float d = std::hypot((u - su) * aspect, v - sv);
        const float disc = 1.0f - smoothstep(0.018f, 0.021f, d);
        const float glow = 60.0f * std::exp(-d * 40.0f);
        return sky + Rgb{1.0f, 0.95f, 0.85f} * (3000.0f * disc + glow);
    }
    // Interior: wall above v = 0.7, floor below; lit by the lamp with inverse-square falloff
    // and by a little daylight near the window.
    const float dx = (u - lamp_u) * aspect, dy = v - lamp_v;
    const float r2 = dx * dx + dy * dy;
    const float bulb = 1.0f - smoothstep(0.012f, 0.016f, std::sqrt(r2));
    float lamp = 0.02f / (r2 + 0.01f);
    float daylight = 0.15f * std::exp(-std::abs(u - 0.72f) * 4.0f) * (v > 0.6f ? 1.0f : 0.5f);
    Rgb albedo{0.55f, 0.50f, 0.45f};
    if (v > 0.7f) {
        // A checkered floor: local contrast to preserve.
        bool check = (static_cast<int>(u * 16) + static_cast<int>((v - 0.7f) * 40)) % 2 == 0;
        albedo = check ? Rgb{0.6f, 0.55f, 0.5f} : Rgb{0.12f, 0.1f, 0.09f};
    }
    const float grain = 0.9f + 0.2f * hash_noise(px, py);
    Rgb lit = Rgb{lamp_colour.r * lamp * albedo.r, lamp_colour.g * lamp * albedo.g, lamp_colour.b * lamp * albedo.b} * grain +
          Rgb{0.8f * albedo.r, 0.9f * albedo.g, 1.0f * albedo.b} * (daylight * grain);
    return lit + lamp_colour * (400.0f * bulb);
}

}  // namespace

Image make_sample_scene(int width, int height) {
    Image img(width, height);
    const float aspect = static_cast<float>(width) / static_cast<float>(std::max(height, 1));
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            auto row = img.row(y);
            for (int x = 0; x < width; ++x) {
                // 2x2 supersampling for smooth edges.
                Rgb sum{0, 0, 0};
                for (int s = 0; s < 4; ++s) {
                    float u = (x + 0.25f + 0.5f * (s & 1)) / width;
                    float v = (y + 0.25f + 0.5f * (s >> 1)) / height;
                    sum = sum + shade(u, v, aspect, x, y);
                }
                row[3 * x] = sum.r / 4;
                row[3 * x + 1] = sum.g / 4;
                row[3 * x + 2] = sum.b / 4;
            }
        }
    });
    return img;
}

}  // namespace hdrtone
