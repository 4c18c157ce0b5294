// SPDX-License-Identifier: MIT
#pragma once
// Internal pieces of Mantiuk, Myszkowski & Seidel 2006 (operators.md section 2.7): the
// contrast pyramid and its operators (mantiuk06_pyramid.cpp), the transducer
// (mantiuk06_transducer.cpp) and the preconditioned conjugate-gradient solve of the
// multi-level least squares (mantiuk06_solver.cpp). Exposed for tests.

#include <cstddef>
#include <span>
#include <vector>

#include "core/huge_pages.hpp"
#include "hdrtone/image.hpp"

namespace hdrtone::tmo::m06 {

// The operator's planes: floats left uninitialised by resize (every one is written before it
// is read), so their pages are first touched by the parallel loops that fill them instead of
// a serial zero fill; big ones on transparent huge pages (core/huge_pages.hpp).
using Plane = std::vector<float, detail::HugePageAllocator<float>>;

// ---- Pyramid -----------------------------------------------------------------------------
// Level 0 is the full plane; level k+1 has floor(w/2) x floor(h/2) pixels, each the mean of a
// 2x2 block of level k, except that the last column (row) of an odd-sized level also takes the
// leftover column (row): every fine pixel belongs to exactly one coarse cell (area-weighted
// down-sampling: a coarse value is the mean over its cell's level-0 pixels, so the children
// are weighted by their level-0 areas). Levels are added while both sides stay >= 3. All levels
// live in one arena.
struct LevelSize {
    int width = 0, height = 0;
    std::size_t offset = 0;  // of the level's first value in the arena
    std::vector<int> cols, rows;  // level-0 columns (rows) in each cell column (row)
    std::size_t size() const { return static_cast<std::size_t>(width) * height; }
};
struct Layout {
    std::vector<LevelSize> levels;
    std::size_t total = 0;  // values in the arena
};
Layout make_layout(int width, int height);

// The fine index range [cell_first(i), cell_last(i, ...)) of coarse cell i along an axis of
// n_fine samples cut into n_coarse cells: two samples, the last cell also the leftover one.
inline int cell_first(int i) { return 2 * i; }
inline int cell_last(int i, int n_coarse, int n_fine) { return i == n_coarse - 1 ? n_fine : 2 * i + 2; }

// coarse = D fine (one level down).
void downsample(std::span<const float> fine, const LevelSize& f, std::span<float> coarse, const LevelSize& c);
// fine += D^T coarse: the exact transpose of downsample (each fine pixel gets its cell's value
// times its own level-0 area over the cell's).
void add_downsample_transpose(std::span<const float> coarse, const LevelSize& c, std::span<float> fine,
                              const LevelSize& f);
// The pieces of add_downsample_transpose, for loops that fuse it with other work on a fine
// row: each fine column's share f.cols[x] / c.cols[x's cell], and one fine row y.
std::vector<float> column_shares(const LevelSize& f, const LevelSize& c);
void add_downsample_transpose_row(std::span<const float> coarse, const LevelSize& c,
                                  const LevelSize& f, std::span<const float> shares, int y,
                                  float* frow);
// Fills levels 1.. of the arena from level 0.
void build_pyramid(std::span<float> arena, const Layout& layout);

// Forward differences of one level: gx(x, y) = v(x+1, y) - v(x, y), 0 in the last column;
// gy likewise, 0 in the last row.
void gradients(std::span<const float> v, const LevelSize& s, std::span<float> gx, std::span<float> gy);

// ---- Transducer ----------------------------------------------------------------------------
// Section 3 of the paper: the contrast discrimination threshold in Weber-fraction units,
// dW(W) = 0.0928 W^1.08 + 0.0046 W^-0.183 (fitted to Whittle's data), and the transducer
// R = T(W) = integral_0^W dw / dW(w), the response in JND units. G (log10 contrast) enters
// through W = 10^|G| - 1. Both directions are tables built once by numerical integration.
double transducer(double g);          // |G| (decades) -> response R (JNDs), odd in G
double inverse_transducer(double r);  // R -> G, odd in R
// The response of the largest contrast pfstmo tabulates (W = 10510), to scale equalisation.
double transducer_reference_max();
// Contrast mapping (section 6.1) of every value, in place: G = inverse_transducer(factor *
// R) / detail with R = transducer(detail * G), each step rounded to float as in the scalar
// form. One call per row keeps the table look-ups inline (a call per value costs more).
void map_contrast_in_place(std::span<float> g, double detail, float factor);

// ---- The least-squares system ----------------------------------------------------------------
// Minimise sum_k sum_pixels wx_k (d/dx (D_k x) - Gx_k)^2 + wy_k (d/dy (D_k x) - Gy_k)^2 over the
// levels k, D_k the down-sampling to level k. Normal equations A x = b with
// A = sum_k D_k^T grad^T W_k grad D_k, b = sum_k D_k^T grad^T W_k G_k.
struct System {
    Layout layout;
    Plane wx, wy;    // per-level weights, arena layout
    Plane b;         // level-0 plane
    Plane inv_diag;  // 1 / diag(A), level-0 plane
    // Multilevel (additive, BPX-like) preconditioner
    // M^-1 = D^-1 + coarse_damping sum_{k>=1} P_k diag(P_k^T A P_k)^-1 P_k^T, P_k the
    // piecewise-constant prolongation from level k: coarse_damping A_P^2 / d_k(P) per cell of
    // levels >= 1.
    Plane coarse_scale;
};
// The levels' corrections overlap (each coarse level corrects again what the coarser ones
// did), so their plain sum overshoots the smooth components. Damped to 0.3, CG needs 19
// instead of 25 iterations on the 8 MP atrium, 24 instead of 27 and 23 instead of 26 on 1k
// forest_slope and kiara_1_dawn (tolerance 1e-3); 0.2-0.5 are all about as good.
inline constexpr float coarse_damping = 0.3f;
// Builds the system from target gradients (arena layout) and their weights.
// The target gradients are consumed (their storage is reused); `spare`, if given, receives
// storage of at least one arena that the system does not keep, for the caller to reuse.
System make_system(const Layout& layout, Plane gx, Plane gy, Plane wx, Plane wy,
                   Plane* spare = nullptr);
// out = A x (x and out: level-0 planes); returns x . out (deterministic, as dot()). `scratch`
// is resized to the arena.
double apply(const System& sys, std::span<const float> x, std::span<float> out, Plane& scratch);

struct SolveReport {
    int iterations = 0;
    double relative_residual = 0;  // ||b - A x|| / ||b|| at the end
    bool converged = false;
};
// z = M^-1 r for the multilevel preconditioner (level 0: Jacobi); returns r . z.
double precondition(const System& sys, std::span<const float> r, std::span<float> z,
                    Plane& scratch);
// The solver's planes, which a caller may fill with storage it has (fresh memory costs page
// faults); their contents do not matter.
struct Workspace {
    Plane r, z, p, ap, scratch, pre_scratch;
};
// Preconditioned conjugate gradients from the given x until the true residual
// ||b - A x|| <= tol ||b|| (restarting when the recursive residual drifted), or max_iterations.
SolveReport solve(const System& sys, std::span<float> x, double tol, int max_iterations,
                  Workspace& ws);
SolveReport solve(const System& sys, std::span<float> x, double tol, int max_iterations);

// Deterministic dot product of two level-0 planes of a width x height image (chunk partials
// in double, combined in chunk order).
double dot(std::span<const float> a, std::span<const float> b, int width, int height);

}  // namespace hdrtone::tmo::m06
