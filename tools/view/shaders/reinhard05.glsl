// reinhard05 (src/tmo/reinhard05.cpp): I_a = l (c C + (1 - c) L) + (1 - l) I_global per channel,
// response C / (C + (f I_a)^m), normalised by the smallest and largest response of the image
// (u_lo, u_inv; computed by the page over the data).
uniform float p_chromatic, p_light, u_f, u_m, u_lo, u_inv, u_normalise;
uniform vec3 u_global;
vec3 tone(vec3 col) {
    float lx = luminance(col);
    vec3 ia = p_light * (p_chromatic * col + (1.0 - p_chromatic) * lx) + (1.0 - p_light) * u_global;
    vec3 adapted = pow(u_f * ia, vec3(u_m));
    vec3 r;
    for (int i = 0; i < 3; ++i) r[i] = col[i] > 0.0 ? col[i] / (col[i] + adapted[i]) : 0.0;
    if (u_normalise < 0.5) return r;
    return clamp((r - u_lo) * u_inv, 0.0, 1.0);
}
