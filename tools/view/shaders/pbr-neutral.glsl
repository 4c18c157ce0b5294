// pbr-neutral (src/tmo/display_curves.cpp): Khronos PBR Neutral
vec3 tone(vec3 c) {
    const float f90 = 0.04, ks = 0.8 - f90, kd = 0.15;
    float x = min(c.r, min(c.g, c.b));
    float offset = x < 2.0 * f90 ? x - x * x / (4.0 * f90) : f90;
    c -= offset;
    float peak = max(c.r, max(c.g, c.b));
    if (peak <= ks) return unit3(c);
    float d = 1.0 - ks;
    float new_peak = 1.0 - d * d / (peak + d - ks);
    float g = 1.0 - 1.0 / (kd * (peak - new_peak) + 1.0);
    return unit3(c * (new_peak / peak) * (1.0 - g) + new_peak * g);
}
