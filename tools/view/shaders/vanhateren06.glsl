// vanhateren06 (src/tmo/vanhateren06.cpp): I = L A_pupil scale trolands; the outer-segment signal
// x is the root of a_C x^5 + x^4 = 1 / (C_beta + k_beta I), solved here per pixel by Newton from
// above as vanhateren06_outer_segment does (the CPU interpolates a table of it, within 2e-6);
// the response 1 - x / x(0) is the display value (the constants and u_x_max = x(0) come from
// hdrtone/tmo/vanhateren06.hpp). Colour
// by ratio^s or Mantiuk 2009 with the response's log-log slope over 1 %, clipped to 1.
uniform float p_pupil_area, p_luminance_scale, p_saturation, p_color, u_a_c, u_c_beta, u_k_beta, u_x_max;
float outer_segment(float trolands) {
    float a = u_a_c;
    float rhs = 1.0 / (u_c_beta + u_k_beta * max(trolands, 0.0));
    float x = min(pow(rhs, 0.25), pow(rhs / a, 0.2));
    for (int it = 0; it < 40; ++it) {
        float x3 = x * x * x;
        float next = x - ((a * x + 1.0) * x3 * x - rhs) / ((5.0 * a * x + 4.0) * x3);
        if (!(next < x)) break;
        x = next;
    }
    return x;
}
float response(float trolands) {
    if (!(trolands > 0.0)) return 0.0;
    return clamp(1.0 - outer_segment(trolands) / u_x_max, 0.0, 1.0);
}
vec3 tone(vec3 c) {
    float l = luminance(c);
    float area = p_pupil_area * p_luminance_scale;
    float r = response(l * area);
    float s = p_saturation;
    if (p_color > 0.5) {
        float up = response(l * area * 1.01);
        s *= mantiuk09_saturation(r > 0.0 ? log(up / r) / log(1.01) : 1.0);
    }
    return min(recolor(c, l, r, s), vec3(1.0));
}
