// mai11 (src/tmo/mai11.cpp, Mai11Curve): per channel, the piecewise-linear curve over
// log10 max(v, floor) in bins of u_delta decades from u_log_min: u_nodes, bins + 1 values built
// by mai11_curve from the image's histogram (hdrtone embeds them for EV 0; the page rebuilds
// them for other exposures).
uniform float u_nodes[151];
uniform float u_log_min, u_delta, u_floor;
float mai11_curve(float v) {
    float t = (log2(max(v, u_floor)) * 0.30102999566398119521 - u_log_min) / u_delta;
    if (!(t > 0.0)) return u_nodes[0];
    if (t >= 150.0) return u_nodes[150];
    int i = int(t);
    return u_nodes[i] + (u_nodes[i + 1] - u_nodes[i]) * (t - float(i));
}
vec3 tone(vec3 c) { return vec3(mai11_curve(c.r), mai11_curve(c.g), mai11_curve(c.b)); }
