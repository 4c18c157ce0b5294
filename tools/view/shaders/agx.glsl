// agx (src/tmo/display_curves.cpp): AgX minimal, inset, log2 over 16.5 stops, the sigmoid
// polynomial, the look (p_look: 0 none, 1 golden, 2 punchy, the registry's choice order), outset.
uniform float p_look;
vec3 mul_rows(vec3 r0, vec3 r1, vec3 r2, vec3 v) {
    return vec3(r0.x * v.x + r0.y * v.y + r0.z * v.z, r1.x * v.x + r1.y * v.y + r1.z * v.z, r2.x * v.x + r2.y * v.y + r2.z * v.z);
}
float sigmoid(float t) {
    return ((((((15.5 * t - 40.14) * t + 31.96) * t - 6.868) * t + 0.4298) * t + 0.1191) * t) - 0.00232;
}
vec3 tone(vec3 c) {
    const float min_ev = -12.47393, max_ev = 4.026069;
    vec3 v = mul_rows(vec3(0.842479, 0.078434, 0.079224), vec3(0.042328, 0.878469, 0.079166), vec3(0.042376, 0.078434, 0.879143), c);
    for (int i = 0; i < 3; ++i) {
        float ev = clamp(log2(max(v[i], 1e-10)), min_ev, max_ev);
        v[i] = sigmoid((ev - min_ev) / (max_ev - min_ev));
    }
    int look = int(p_look + 0.5);
    if (look != 0) {
        vec3 slope = look == 1 ? vec3(1.0, 0.9, 0.5) : vec3(1.0);
        float power = look == 1 ? 0.8 : 1.35, saturation = look == 1 ? 0.8 : 1.4;
        v = pow(max(v * slope, vec3(0.0)), vec3(power));
        float luma = luminance(v);
        v = luma + saturation * (v - luma);
    }
    v = mul_rows(vec3(1.196879, -0.098021, -0.099030), vec3(-0.052897, 1.151903, -0.098961), vec3(-0.052972, -0.098043, 1.151074), v);
    return unit3(v);
}
