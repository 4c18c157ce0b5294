// SPDX-License-Identifier: MIT
#pragma once
// Internal: the steps of TMQI (hdrtone/tmqi.hpp), exposed so tests can pin each one.

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "hdrtone/image.hpp"

namespace hdrtone::tmqi_detail {

// The paper's luminance weights at double precision (the same numbers as luma_* of color.hpp,
// which are floats: TMQI works on 2^32-scaled values, where float weights would shift Y).
inline constexpr double weight_r = 0.2126;
inline constexpr double weight_g = 0.7152;
inline constexpr double weight_b = 0.0722;

inline constexpr int window = 11;  // Gaussian window side, sigma 1.5
inline constexpr int radius = 5;
inline constexpr std::array<double, 5> frequencies{16, 8, 4, 2, 1};  // cycles/degree, eq. 4
inline constexpr std::array<double, 5> scale_weights{0.0448, 0.2856, 0.3001, 0.2363, 0.1333};

// x rounded to the nearest integer (ties to even) for |x| < 2^51: adding and subtracting
// 1.5 * 2^52 rounds in the FPU's default mode. std::round is a library call without SSE4.1, and
// this vectorises. NaN stays NaN.
inline double nearest_integer(double x) {
    constexpr double magic = 6755399441055744.0;
    return (x + magic) - magic;
}

// A luminance plane: width * height doubles, row-major.
struct Luma {
    int width = 0;
    int height = 0;
    std::vector<double> values;
};

// Step 1's rescale of the HDR luminance: Y <- factor (Y - min). Throws on non-finite values.
struct HdrScale {
    double min = 0;
    double factor = 0;  // round((2^32 - 1) / (max - min)); 0 for a constant image
};
HdrScale hdr_scale(const Image& hdr);

// The full-resolution luminance of a pair, a row at a time (no full-size planes: on a 2 MP
// pair two double planes are 32 MB of fresh memory, whose page faults cost more than the
// arithmetic here). The LDR is 8-bit codes (3 per pixel) or an image of checked k/255 values.
class Source {
  public:
    Source(const Image& hdr, std::span<const std::uint8_t> codes);
    Source(const Image& hdr, const Image& ldr);
    int width(int level = 0) const { return level == 0 ? hdr_.width() : (hdr_.width() + 1) / 2; }
    int height(int level = 0) const { return level == 0 ? hdr_.height() : (hdr_.height() + 1) / 2; }
    void hdr_row(int y, double* out) const;  // rescaled HDR Y of row y
    void ldr_row(int y, double* out) const;  // LDR Y of row y
    // Row y of both luminances at level 0 (full resolution) or 1 (one reduce_half step);
    // scratch is resized as needed.
    void rows(int level, int y, double* h, double* l, std::vector<double>& scratch) const;

  private:
    const Image& hdr_;
    HdrScale scale_;
    const std::uint8_t* codes_ = nullptr;
    const Image* ldr_ = nullptr;
};

// HDR Y, rescaled to [0, 2^32 - 1] with the rounded factor, as a plane (for tests).
Luma hdr_luminance(const Image& hdr);
// LDR Y of 8-bit RGB code values (3 per pixel).
Luma ldr_luminance(std::span<const std::uint8_t> rgb, int width, int height);
// The 2x2 mean (symmetric padding at the bottom and right), decimated by 2:
// ceil(width / 2) x ceil(height / 2).
Luma reduce_half(const Luma& in);
// Both luminances of a source after two reduce_half steps (level 2): {HDR, LDR}.
std::pair<Luma, Luma> reduce_level1(const Source& source);

// The 1-D Gaussian (sigma 1.5, 11 taps) normalised to sum 1; the 2-D window is its outer product.
const std::array<double, window>& gaussian_taps();
// Mannos-Sakrison CSF (eq. 4) and the visibility threshold tau = 128 / (1.4 CSF(f)).
double csf(double f);
double visibility_threshold(double f);
// Phi((sigma - tau) / (tau / 3)): the signal-visibility mapping of a local deviation (eq. 3),
// from a cubic Hermite table of Phi (|error| < 1e-10).
double visibility(double sigma, double tau);

// S_f of one scale (eq. 5 averaged over the valid region); h and l are the same size, at least
// 11x11. map (optional): the valid region's s values, (width - 10) * (height - 10) floats.
double structural_fidelity(const Luma& h, const Luma& l, double f, std::vector<float>* map);
double structural_fidelity(const Source& source, int level, double f, std::vector<float>* map);

struct Naturalness {
    double mean = 0;      // m
    double contrast = 0;  // c
    double p_m = 0, p_c = 0;
    double n = 0;
};
Naturalness naturalness(const Luma& l);
Naturalness naturalness(const Source& source);

// Eq. 10.
double combine(double s, double n);

}  // namespace hdrtone::tmqi_detail
