#version 300 es
// SPDX-License-Identifier: MIT
// The pipeline around every live operator, as tone_map runs it (src/tmo/pipeline.cpp):
// exposure, the operator (tone(), in <operator>.glsl), then --encode for display-linear
// operators, then the PNG writer's rounding round(clamp(v, 0, 1) * 255) (src/io/encode.hpp).
precision highp float;
precision highp int;
precision highp sampler2D;

uniform sampler2D u_image;  // RGB16F, row 0 = the top row of the tile
uniform ivec2 u_size;       // tile width, height
uniform vec2 u_origin;      // tile coordinate at the top-left corner of the canvas
uniform float u_zoom;       // canvas pixels per image pixel
uniform float u_canvas_height;
uniform float u_scale;      // 2^EV, rounded to float as tone_map does
uniform int u_encode;       // 0: display-encoded operator, 1: srgb, 2: gamma:G, 3: linear
uniform float u_inv_gamma;  // float(1 / G)
uniform int u_mode;         // 0: tone-mapped, 1: false colour of log2 luminance, 2: clipped pixels
uniform vec2 u_log_range;   // log2 luminance at the two ends of the false-colour ramp
out vec4 frag;

vec3 tone(vec3 c);

const float largest = 3.4028234663852886e38;
float finite_or_zero(float v) { return (isnan(v) || isinf(v)) ? 0.0 : v; }
float unit(float v) { return v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0; }
vec3 unit3(vec3 v) { return vec3(unit(v.r), unit(v.g), unit(v.b)); }
// hdrtone/color.hpp: Rec.709 weights, in the same order.
float luminance(vec3 c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }
// ln(1 + x) without losing x when it is small (Goldberg's trick; GLSL has no log1p).
float log1p_(float x) {
    float u = 1.0 + x;
    return u == 1.0 ? x : log(u) * x / (u - 1.0);
}
// tmo/color_transfer.hpp: C_out = (C / L_in)^s L_out, black when L_in = 0.
vec3 recolor(vec3 c, float l_in, float l_out, float s) {
    if (!(l_in > 0.0)) return vec3(0.0);
    if (s == 1.0) return c * (l_out / l_in);
    return pow(c / l_in, vec3(s)) * l_out;
}
// Mantiuk et al. 2009's s(c), k1 = 1.48, k2 = 0.82.
float mantiuk09_saturation(float contrast) {
    if (!(contrast > 0.0)) return 0.0;
    float ck = pow(contrast, 0.82);
    return (1.0 + 1.48) * ck / (1.0 + 1.48 * ck);
}
float encode_srgb(float v) {
    if (!(v > 0.0)) return 0.0;
    if (v <= 0.0031308) return 12.92 * v;
    return 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}
float quantise(float v) {
    if (!(v > 0.0)) return 0.0;
    if (v >= 1.0) return 1.0;
    return floor(v * 255.0 + 0.5) / 255.0;
}
vec3 display(vec3 v) {
    vec3 r;
    for (int i = 0; i < 3; ++i) {
        float x = finite_or_zero(v[i]);
        if (u_encode == 1) x = unit(encode_srgb(v[i] > 0.0 ? v[i] : 0.0));
        else if (u_encode == 2) x = (v[i] > 0.0 && !isinf(v[i])) ? unit(pow(v[i], u_inv_gamma)) : (v[i] > 0.0 ? 1.0 : 0.0);
        r[i] = quantise(x);
    }
    return r;
}
vec3 false_colour(float t) {
    t = clamp(t, 0.0, 1.0);
    // a blue - cyan - green - yellow - red ramp
    vec3 a = vec3(0.0, 0.0, 0.5), b = vec3(0.0, 0.7, 1.0), c = vec3(0.1, 0.9, 0.1), d = vec3(1.0, 0.9, 0.0), e = vec3(0.9, 0.0, 0.0);
    if (t < 0.25) return mix(a, b, t * 4.0);
    if (t < 0.5) return mix(b, c, t * 4.0 - 1.0);
    if (t < 0.75) return mix(c, d, t * 4.0 - 2.0);
    return mix(d, e, t * 4.0 - 3.0);
}

void main() {
    vec2 canvas = vec2(gl_FragCoord.x, u_canvas_height - gl_FragCoord.y);
    vec2 p = floor(canvas / u_zoom + u_origin);
    // Outside this texture (one tile of the image): left to the other tiles or the background.
    if (p.x < 0.0 || p.y < 0.0 || p.x >= float(u_size.x) || p.y >= float(u_size.y)) discard;
    vec3 c = texelFetch(u_image, ivec2(p), 0).rgb;
    // tone_map: NaN, infinite and negative values become 0; exposure never overflows.
    for (int i = 0; i < 3; ++i) c[i] = (c[i] > 0.0 && c[i] <= largest) ? min(c[i] * u_scale, largest) : 0.0;
    if (u_mode == 1) {
        float l = luminance(c);
        frag = vec4(l > 0.0 ? false_colour((log2(l) - u_log_range.x) / (u_log_range.y - u_log_range.x)) : vec3(0.0), 1.0);
        return;
    }
    vec3 v = display(tone(c));
    if (u_mode == 2) {
        if (v.r >= 1.0 || v.g >= 1.0 || v.b >= 1.0) v = vec3(1.0, 0.0, 0.0);
        else if (v.r <= 0.0 && v.g <= 0.0 && v.b <= 0.0) v = vec3(0.0, 0.0, 1.0);
    }
    frag = vec4(v, 1.0);
}
