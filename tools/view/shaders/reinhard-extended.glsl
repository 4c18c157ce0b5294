// reinhard-extended (src/tmo/display_curves.cpp): x (1 + x / L_w^2) / (1 + x) on luminance;
// u_inv_white2 = 1 / L_w^2 (0 for an infinite white), colour by ratio^s or Mantiuk 2009.
uniform float u_inv_white2, p_saturation, p_color;
float curve(float x) { return x * (1.0 + x * u_inv_white2) / (1.0 + x); }
float slope(float x) { float t = x * u_inv_white2; return 1.0 + t / (1.0 + t) - x / (1.0 + x); }
vec3 tone(vec3 c) {
    float l = luminance(c);
    float s = p_color > 0.5 ? p_saturation * mantiuk09_saturation(slope(l)) : p_saturation;
    return unit3(recolor(c, l, curve(l), s));
}
