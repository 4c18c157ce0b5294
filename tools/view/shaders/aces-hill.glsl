// aces-hill (src/tmo/display_curves.cpp): sRGB -> AP1 with the RRT saturation, the RRT+ODT fit,
// ODT saturation with AP1 -> sRGB. Rows written out, in the C++ order of the sums.
vec3 mul_rows(vec3 r0, vec3 r1, vec3 r2, vec3 v) {
    return vec3(r0.x * v.x + r0.y * v.y + r0.z * v.z, r1.x * v.x + r1.y * v.y + r1.z * v.z, r2.x * v.x + r2.y * v.y + r2.z * v.z);
}
vec3 tone(vec3 c) {
    vec3 v = mul_rows(vec3(0.59719, 0.35458, 0.04823), vec3(0.07600, 0.90834, 0.01566), vec3(0.02840, 0.13383, 0.83777), c);
    vec3 a = v * (v + 0.0245786) - 0.000090537;
    vec3 b = v * (0.983729 * v + 0.4329510) + 0.238081;
    v = a / b;
    v = mul_rows(vec3(1.60475, -0.53108, -0.07367), vec3(-0.10208, 1.10813, -0.00605), vec3(-0.00327, -0.07276, 1.07602), v);
    return unit3(v);
}
