// drago03 (src/tmo/drago03.cpp): L_d = norm ln(1 + L_w) / ln(2 + 8 (L_w / L_wmax)^p), with
// L_w = L / L_wa; u_inv_avg, u_l_max, u_norm, u_bias_p computed in double by the page.
uniform float u_inv_avg, u_l_max, u_norm, u_bias_p, u_black, p_saturation, p_color;
vec3 tone(vec3 c) {
    float l = luminance(c);
    if (u_black > 0.5) return recolor(c, l, 0.0, p_saturation);
    float lw = l * u_inv_avg;
    float t = pow(lw / u_l_max, u_bias_p);
    float base = log(2.0 + 8.0 * t), num = log1p_(lw);
    float s = p_saturation;
    if (p_color > 0.5) {
        float first = lw > 0.0 ? lw / ((1.0 + lw) * num) : 1.0;
        s *= mantiuk09_saturation(first - 8.0 * u_bias_p * t / ((2.0 + 8.0 * t) * base));
    }
    return recolor(c, l, u_norm * num / base, s);
}
