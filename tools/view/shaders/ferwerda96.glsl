// ferwerda96 (src/tmo/ferwerda96.cpp): C_d = clamp(m_C C + v m_R k L) / L_dmax per channel, C in
// cd/m^2 (the exposed input times --luminance-scale); u_cone = float(m_C / L_dmax) and
// u_rod = float(v m_R k / L_dmax) from the TVI fits, computed in double by the page; u_black for
// a black image (L_wa = 0).
uniform float p_luminance_scale, u_cone, u_black;
uniform vec3 u_rod;
vec3 tone(vec3 c) {
    if (u_black > 0.5) return vec3(0.0);
    c *= p_luminance_scale;
    return clamp(u_cone * c + u_rod * luminance(c), 0.0, 1.0);
}
