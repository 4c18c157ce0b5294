// lottes (src/tmo/display_curves.cpp): x^a / (x^(a d) b + c), b and c solved in double by the page
uniform float u_a, u_ad, u_b, u_c;
vec3 tone(vec3 x) { return unit3(pow(x, vec3(u_a)) / (pow(x, vec3(u_ad)) * u_b + u_c)); }
