// pattanaik00, static and global (src/tmo/pattanaik00.cpp, map_pixel): cone and rod responses
// B L^n / (L^n + sigma^n), n = 0.73, of L in cd/m^2; the scene's response mapped linearly into
// the display's ((r - u_x) u_y + u_z, the DisplayMap) and inverted through the display's cone
// response; rods add achromatic light, the cone response's slope over the display's sets the
// saturation. The bleaching factors, sigma^n, the map and the gain come from the page (double).
uniform float p_luminance_scale, u_cone_bleach, u_rod_bleach, u_cone_sigma_n, u_rod_sigma_n;
uniform float u_x, u_y, u_z, u_gain, u_inv_slope_d;
const float n_cone = 0.73;
vec3 tone(vec3 c) {
    c *= p_luminance_scale;
    float l = luminance(c);
    if (!(l > 0.0)) return vec3(0.0);
    float log2_l = log2(l);
    float ln = exp2(n_cone * log2_l);
    float cone_den = ln + u_cone_sigma_n;
    float r_rod = u_rod_bleach * ln / (ln + u_rod_sigma_n);
    float r_cone = u_cone_bleach * ln / cone_den;
    float r_lum = r_rod + r_cone;
    if (r_lum > 0.0) {
        r_rod /= r_lum;
        r_cone /= r_lum;
    }
    float s_color = u_cone_bleach * n_cone * u_cone_sigma_n * ln / (cone_den * cone_den) * u_inv_slope_d;
    float ra = (r_lum - u_x) * u_y + u_z;
    ra = ra < 1.0 ? max(ra, 0.0) : 0.9999999;
    float i = ra > 0.0 ? u_gain * exp2((1.0 / n_cone) * log2(ra / (1.0 - ra))) : 0.0;
    vec3 r;
    for (int k = 0; k < 3; ++k) {
        float chroma = c[k] > 0.0 ? exp2(s_color * (log2(c[k]) - log2_l)) : 0.0;
        r[k] = clamp(i * (chroma * r_cone + r_rod), 0.0, 1.0);
    }
    return r;
}
