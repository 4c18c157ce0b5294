// hable (src/tmo/display_curves.cpp): Uncharted 2, h(2 x) / h(W), blog constants
uniform float p_white;
float hable_partial(float x) {
    const float A = 0.15, B = 0.50, C = 0.10, D = 0.20, E = 0.02, F = 0.30;
    return (x * (A * x + C * B) + D * E) / (x * (A * x + B) + D * F) - E / F;
}
vec3 tone(vec3 c) {
    float w = hable_partial(p_white);
    return vec3(unit(hable_partial(2.0 * c.r) / w), unit(hable_partial(2.0 * c.g) / w), unit(hable_partial(2.0 * c.b) / w));
}
