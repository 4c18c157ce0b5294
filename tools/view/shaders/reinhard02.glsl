// reinhard02, global (src/tmo/reinhard02.cpp): L_s = a / L_av L (eq. 2), then
// L_s (1 + L_s / L_white^2) / (1 + L_s) (eq. 4); u_scale_l = float(a / L_av), u_inv_white2 as
// ReinhardExtendedCurve has it. Colour by ratio^s or Mantiuk 2009.
uniform float u_scale_l, u_inv_white2, p_saturation, p_color;
float curve(float x) { return x * (1.0 + x * u_inv_white2) / (1.0 + x); }
float slope(float x) { float t = x * u_inv_white2; return 1.0 + t / (1.0 + t) - x / (1.0 + x); }
vec3 tone(vec3 c) {
    float l = luminance(c);
    float s = p_color > 0.5 ? p_saturation * mantiuk09_saturation(slope(l * u_scale_l)) : p_saturation;
    return recolor(c, l, curve(l * u_scale_l), s);
}
