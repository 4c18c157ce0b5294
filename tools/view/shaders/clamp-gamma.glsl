// clamp-gamma (src/tmo/basic.cpp): (min(v, V) / V)^(1/G)
uniform float p_value, u_inv_g;
vec3 tone(vec3 c) { return pow(min(c, vec3(p_value)) / p_value, vec3(u_inv_g)); }
