// equalize (src/tmo/basic.cpp): (clamp(v, lo, hi) - lo) / (hi - lo); hi = max value, lo = 0 or
// the min value (--from-min), of the exposed image.
uniform float u_lo, u_hi;
vec3 tone(vec3 c) {
    if (!(u_hi > u_lo)) return vec3(0.0);
    float range = u_hi - u_lo;
    return (clamp(c, vec3(u_lo), vec3(u_hi)) - u_lo) / range;
}
