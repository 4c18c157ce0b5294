// kimkautz08 (src/tmo/kimkautz08.cpp): d = ln(L + 1e-6) - mu, w = exp(-d^2 / (2 sigma^2)),
// k2 = (1 - k1) w + k1, L_d = exp(c2 k2 d + mu) (eqs. 6-8), then the 1st to 99th percentile of
// L_d (u_lo, u_hi) stretched to [0, 1]; colour by ratio. mu, k1, 1 / (2 sigma^2) and the
// percentiles come from the page.
uniform float p_c2, u_mu, u_k1, u_inv_two_var, u_lo, u_hi;
vec3 tone(vec3 c) {
    float l = luminance(c);
    float d = log(l + 1e-6) - u_mu;
    float w = exp(-d * d * u_inv_two_var);
    float ld = exp(p_c2 * ((1.0 - u_k1) * w + u_k1) * d + u_mu);
    float range = u_hi - u_lo;
    float v = range > 0.0 ? (ld - u_lo) / range : (ld >= u_hi ? 1.0 : 0.0);
    return recolor(c, l, clamp(v, 0.0, 1.0), 1.0);
}
