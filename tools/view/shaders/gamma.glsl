// gamma (src/tmo/basic.cpp): (min(v, max) / max)^(1/G), max = largest value of the exposed image
uniform float u_hi, u_inv_g;
vec3 tone(vec3 c) {
    if (!(u_hi > 0.0)) return vec3(0.0);
    return pow(min(c, vec3(u_hi)) / u_hi, vec3(u_inv_g));
}
