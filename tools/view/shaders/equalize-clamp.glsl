// equalize-clamp (src/tmo/basic.cpp): min(v, V) / V
uniform float p_value;
vec3 tone(vec3 c) { return min(c, vec3(p_value)) / p_value; }
