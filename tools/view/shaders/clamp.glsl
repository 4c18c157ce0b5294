// clamp (src/tmo/basic.cpp): v' = min(v, 1)
vec3 tone(vec3 c) { return min(c, vec3(1.0)); }
