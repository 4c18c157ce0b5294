// aces (src/tmo/display_curves.cpp): Narkowicz's fit of 0.6 v, per channel
float narkowicz(float x) { return (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14); }
vec3 tone(vec3 c) { return vec3(unit(narkowicz(0.6 * c.r)), unit(narkowicz(0.6 * c.g)), unit(narkowicz(0.6 * c.b))); }
