// mantiuk08 (src/tmo/mantiuk08_apply.cpp): the tone curve, piecewise linear in log10-log10 over
// nodes every 0.1 from -8 (u_curve: y and the colour exponent s of node 2k, then of 2k + 1,
// solved by the page, js/mantiuk08.js), clamped outside the nodes; colour C_out = (C / L)^s L_out
// with C / L at least the floor; then the inverse display model: (l - offset) gain clamped to
// [0, 1], to the power 1 / gamma.
uniform vec4 u_curve[81];
uniform float u_offset, u_gain, u_display_inv_gamma, u_log_min, u_inv_step, u_floor;
vec2 node(int i) {
    vec4 v = u_curve[i >> 1];
    return (i & 1) == 0 ? v.xy : v.zw;
}
vec3 tone(vec3 c) {
    float l = max(luminance(c), u_floor);
    float t = (log2(l) * 0.30102999566398119521 - u_log_min) * u_inv_step;
    vec2 ys;
    if (!(t > 0.0)) ys = node(0);
    else if (t >= 160.0) ys = node(160);
    else {
        int i = int(t);
        vec2 a = node(i), b = node(i + 1);
        ys = a + (b - a) * (t - float(i));
    }
    float l_out = exp2(ys.x * 3.32192809488736234787);
    vec3 r;
    for (int k = 0; k < 3; ++k) {
        float ratio = max(c[k] / l, u_floor);
        float v = (pow(ratio, ys.y) * l_out - u_offset) * u_gain;
        r[k] = v > 0.0 ? (v < 1.0 ? pow(v, u_display_inv_gamma) : 1.0) : 0.0;
    }
    return r;
}
