// SPDX-License-Identifier: MIT
#include "core/gaussian.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "hdrtone/parallel.hpp"

namespace hdrtone {

namespace {

// Every filter below runs on L independent lines at once, stored interleaved: sample i of
// line l is at data[i * stride + l]. The loops over l have a compile-time length, have no
// dependency between lanes and touch only local arrays and the data, so the compiler turns
// them into SIMD code (4 floats per instruction with plain SSE2). Rows of the plane are
// lanes for the horizontal pass (after a transpose of a block of rows into working space)
// and columns are lanes for the vertical pass (stride = width, no transpose). Each lane
// does the same arithmetic in the same order whatever L and wherever its block starts, and
// the cutting into blocks depends only on the sizes, so results never depend on threads.
using Offset = std::ptrdiff_t;

// Deriche 1993: the Gaussian fitted as a sum of two damped cosines and sines,
//   h(n) = (a0 cos(w0 n/s) + a1 sin(w0 n/s)) e^(-b0 n/s)
//        + (c0 cos(w1 n/s) + c1 sin(w1 n/s)) e^(-b1 n/s)
//        = Re(A0 p0^n) + Re(A1 p1^n),  A0 = a0 - i a1, p0 = e^((-b0 + i w0)/s), A1, p1 likewise,
// applied as sum_{k >= 0} h(k) x(n-k) + sum_{k >= 1} h(k) x(n+k). Run here as two complex
// one-pole recursions per direction (the modal form) instead of Deriche's fourth-order
// direct form: its denominator 1 + d11 + .. + d44 is the product of the four (1 - p), about
// 25 / s^4, so in float its rounding errors grow fast with s (measured: 2e-4 of the peak at
// s = 10.7, 2e-2 at s = 64), and even parallel second-order sections reach 3e-5 at s = 64.
// A complex one-pole section amplifies rounding by only about 1 / sqrt(1 - |p|^2): in float
// the modal form stays within 6e-7 of the peak of the double direct form up to s = 64.
struct Modal {
    float pr[2], pi[2];  // the poles p_j
    float ar[2], ai[2];  // A_j / sum of h over all n: unit gain for a constant
    float kr[2], ki[2];  // 1 / (1 - p_j): the causal state after a constant 1 forever
    float qr[2], qi[2];  // p_j / (1 - p_j): the same for the anticausal state
    int pad;             // mirrored samples filtered beyond each end of a line
};

Modal modal_coefficients(double sigma) {
    using C = std::complex<double>;
    constexpr double a0 = 1.680, a1 = 3.735, b0 = 1.783, b1 = 1.723;
    constexpr double w0 = 0.6318, w1 = 1.997, c0 = -0.6803, c1 = -0.2598;
    const C exact_poles[2] = {std::polar(std::exp(-b0 / sigma), w0 / sigma),
                              std::polar(std::exp(-b1 / sigma), w1 / sigma)};
    const C residues[2] = {C(a0, -a1), C(c0, -c1)};
    Modal m{};
    C poles[2];
    double total = 0;  // sum over every n of h(n), with the poles as the float filter has them
    for (int j = 0; j < 2; ++j) {
        m.pr[j] = static_cast<float>(exact_poles[j].real());
        m.pi[j] = static_cast<float>(exact_poles[j].imag());
        poles[j] = C(m.pr[j], m.pi[j]);
        total += 2 * (residues[j] / (1.0 - poles[j])).real() - residues[j].real();
    }
    for (int j = 0; j < 2; ++j) {
        const C a = residues[j] / total, k = 1.0 / (1.0 - poles[j]), q = poles[j] * k;
        m.ar[j] = static_cast<float>(a.real()), m.ai[j] = static_cast<float>(a.imag());
        m.kr[j] = static_cast<float>(k.real()), m.ki[j] = static_cast<float>(k.imag());
        m.qr[j] = static_cast<float>(q.real()), m.qi[j] = static_cast<float>(q.imag());
    }
    // 6 sigma + 4 of mirrored data, as the double implementation had: the data beyond it
    // count only through the steady state of the last padded sample, and weigh little in
    // the fit (|h| there sums to 1.3e-6 of the whole at sigma 4.2, 2e-5 at sigma 64).
    m.pad = static_cast<int>(std::ceil(6.0 * sigma)) + 4;
    return m;
}

// The causal half, out(i) = sum_{k >= 0} h(k) in(i - k) for i in [0, n): the recursions
// s_j(i) = p_j s_j(i-1) + in(i) start `pad` mirrored samples before the line, in the steady
// state of a constant equal to the first of them.
template <int L>
void causal_pass(const Modal& coefficients, const float* in, Offset stride, int n, float* out) {
    const Modal m = coefficients;  // a local copy: stores through `out` cannot change it
    float sr[2][L], si[2][L];
    const float* first = in + stride * mirror_index(-m.pad, n);
    for (int j = 0; j < 2; ++j)
        for (int l = 0; l < L; ++l) sr[j][l] = first[l] * m.kr[j], si[j][l] = first[l] * m.ki[j];
    const auto step = [&](const float* x, float* y) {
        for (int l = 0; l < L; ++l) {
            float output[2];
            for (int j = 0; j < 2; ++j) {
                const float re = m.pr[j] * sr[j][l] - m.pi[j] * si[j][l] + x[l];
                const float im = m.pr[j] * si[j][l] + m.pi[j] * sr[j][l];
                sr[j][l] = re, si[j][l] = im;
                output[j] = m.ar[j] * re - m.ai[j] * im;
            }
            y[l] = output[0] + output[1];
        }
    };
    float discard[L];
    for (long i = -m.pad; i < 0; ++i) step(in + stride * mirror_index(i, n), discard);
    for (Offset i = 0; i < n; ++i) step(in + stride * i, out + stride * i);
}

// The anticausal half added to the causal one already in `out`: out(i) += sum_{k >= 1}
// h(k) in(i + k), through u_j(i) = p_j (u_j(i+1) + in(i+1)) from `pad` mirrored samples past
// the end of the line.
template <int L>
void anticausal_pass(const Modal& coefficients, const float* in, Offset stride, int n, float* out) {
    const Modal m = coefficients;
    float ur[2][L], ui[2][L];
    const long last = static_cast<long>(n) - 1 + m.pad;
    const float* end = in + stride * mirror_index(last, n);
    for (int j = 0; j < 2; ++j)
        for (int l = 0; l < L; ++l) ur[j][l] = end[l] * m.qr[j], ui[j][l] = end[l] * m.qi[j];
    // u(i) -> u(i-1); with `y`, first adds the output of u(i) to it.
    const auto step = [&](const float* x, float* y) {
        for (int l = 0; l < L; ++l) {
            if (y)
                y[l] += (m.ar[0] * ur[0][l] - m.ai[0] * ui[0][l]) +
                        (m.ar[1] * ur[1][l] - m.ai[1] * ui[1][l]);
            for (int j = 0; j < 2; ++j) {
                const float re = ur[j][l] + x[l], im = ui[j][l];
                ur[j][l] = m.pr[j] * re - m.pi[j] * im;
                ui[j][l] = m.pr[j] * im + m.pi[j] * re;
            }
        }
    };
    for (long i = last; i >= n; --i) step(in + stride * mirror_index(i, n), nullptr);
    for (Offset i = n - 1; i >= 0; --i) step(in + stride * i, out + stride * i);
}

// Calls f(std::integral_constant<int, V>{}) for the V of Values equal to `value` (the last
// of Values when none is): loop counts that vary at run time become compile-time constants.
template <int... Values, typename F>
void with_constant(int value, F&& f) {
    constexpr int values[] = {Values...};
    const bool found =
        ((value == Values && (f(std::integral_constant<int, Values>{}), true)) || ...);
    if (!found) f(std::integral_constant<int, values[sizeof...(Values) - 1]>{});
}

struct Block {
    int first, lanes;
};

// A set of lane counts, widest first: [0, count) is cut into blocks of the widest count
// that is at most `widest` and fits, then of the narrower ones. Each count is a separate
// instantiation of the passes.
template <int... Lanes>
struct LaneCounts {
    static constexpr int values[] = {Lanes...};
    static std::vector<Block> cut(int count, int widest) {
        std::vector<Block> blocks;
        int at = 0;
        for (int lanes : values) {
            if (lanes > widest) continue;
            for (; count - at >= lanes; at += lanes) blocks.push_back({at, lanes});
        }
        return blocks;
    }
    template <typename F>
    static void dispatch(int lanes, F&& f) {
        with_constant<Lanes...>(lanes, f);
    }
};

// The vertical pass takes strips of up to 256 columns: each row of a strip is then a run of
// 1 KiB, which the hardware prefetchers stream. (Narrower strips, whose input and output
// would stay in L2 for the anticausal sweep, measured slower: every row of a strip starts a
// new page, which the prefetchers do not cross, and for widths that are multiples of 1024
// all the rows of a strip fall into the same few L2 sets. Strips of 1024 measured no faster
// than 256, and fewer strips share out less evenly between threads on a loaded machine.) A
// strip is at most a quarter of the width.
using StripLanes = LaneCounts<256, 64, 16, 4, 1>;
int widest_strip(int width) {
    for (int lanes : StripLanes::values)
        if (4 * lanes <= width) return lanes;
    return 1;
}
// The horizontal pass takes blocks of 16 rows: 16 lanes are four SSE registers per
// recursion, enough independent work to hide the latency of one step, and a block's two
// working copies (2 x 16 rows, 512 KiB at width 4096) stay in L2 between the sweeps.
using RowLanes = LaneCounts<16, 4, 1>;

// L rows of `width` floats (row stride `width`) to and from lanes: t[x * L + l] = rows[l][x].
// Of the loop orders tried these were the fastest (L2-resident, L = 16: 0.18 and 0.20 ns per
// pixel; the same order for both, or tiles the other way round, took up to 0.9).
template <int L>
void rows_to_lanes(const float* rows, int width, float* t) {
    for (int x = 0; x < width; ++x)
        for (int l = 0; l < L; ++l)
            t[static_cast<Offset>(x) * L + l] = rows[static_cast<Offset>(l) * width + x];
}

template <int L>
void lanes_to_rows(const float* t, int width, float* rows) {
    constexpr int tile = 16;  // a fixed count: each row's run of 16 is written as 4 vectors
    int x0 = 0;
    for (; x0 + tile <= width; x0 += tile) {
        for (int l = 0; l < L; ++l) {
            const float* from = t + static_cast<Offset>(x0) * L + l;
            float* to = rows + static_cast<Offset>(l) * width + x0;
            for (int x = 0; x < tile; ++x) to[x] = from[x * L];
        }
    }
    for (int x = x0; x < width; ++x)
        for (int l = 0; l < L; ++l)
            rows[static_cast<Offset>(l) * width + x] = t[static_cast<Offset>(x) * L + l];
}

// Recursive horizontal pass, in -> dst. A block of L rows is transposed into lanes in dst's
// rows (free until the block's result lands there), filtered into work's rows, then
// transposed back into dst. Nothing is allocated: both working copies are the block's own
// rows of the two planes.
void recursive_rows(const Modal& m, const float* in, float* dst, float* work, int width,
                    int height) {
    const std::vector<Block> blocks = RowLanes::cut(height, 16);
    parallel_for(static_cast<int>(blocks.size()), [&](int b) {
        const Offset at = static_cast<Offset>(blocks[b].first) * width;
        RowLanes::dispatch(blocks[b].lanes, [&](auto lanes) {
            constexpr int L = decltype(lanes)::value;
            rows_to_lanes<L>(in + at, width, dst + at);
            causal_pass<L>(m, dst + at, L, width, work + at);
            anticausal_pass<L>(m, dst + at, L, width, work + at);
            lanes_to_rows<L>(work + at, width, dst + at);
        });
    });
}

// Recursive vertical pass, in -> out, in strips of columns: the columns are the lanes.
// (Neighbouring strips share a cache line in most rows, but threads sweeping neighbouring
// strips at once measured as fast as threads on strips far apart.)
void recursive_columns(const Modal& m, const float* in, float* out, int width, int height) {
    const std::vector<Block> strips = StripLanes::cut(width, widest_strip(width));
    parallel_for(static_cast<int>(strips.size()), [&](int i) {
        const Offset x0 = strips[i].first;
        StripLanes::dispatch(strips[i].lanes, [&](auto lanes) {
            constexpr int L = decltype(lanes)::value;
            causal_pass<L>(m, in + x0, width, height, out + x0);
            anticausal_pass<L>(m, in + x0, width, height, out + x0);
        });
    });
}

// The direct path: the sampled Gaussian truncated at 4 sigma, normalised in double.
std::vector<float> sampled_kernel(double sigma) {
    const int radius = std::max(1, static_cast<int>(std::ceil(4.0 * sigma)));
    std::vector<float> k(2 * radius + 1);
    double sum = 0;
    std::vector<double> w(k.size());
    for (int i = -radius; i <= radius; ++i)
        sum += w[i + radius] = std::exp(-0.5 * i * i / (sigma * sigma));
    for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<float>(w[i] / sum);
    return k;
}

// Outputs computed together: eight SSE registers of sums.
constexpr int direct_block = 32;

// The radius R is a template parameter so that the loop over the taps is unrolled inside
// the loop over x, which the compiler vectorises over x. (With a run-time tap loop around
// the x loop, GCC's unroll-and-jam fused pairs of taps into a scalar loop over x.) Each
// output sums its taps in order, k = 0 .. 2R, so every x rounds alike, vectorised or not,
// and the results are bit for bit those of the scalar line filter this replaced.
template <int R>
void direct_sums(const float* kernel, const float* const* taps, float* out, int count) {
    float sum[direct_block];
    const auto run = [&](int n) {
        for (int j = 0; j < n; ++j) {
            float s = kernel[0] * taps[0][j];
            for (int k = 1; k <= 2 * R; ++k) s += kernel[k] * taps[k][j];
            sum[j] = s;
        }
        for (int j = 0; j < n; ++j) out[j] = sum[j];
    };
    if (count == direct_block) {
        run(direct_block);  // a fixed count: vector code and vector stores
    } else {
        run(count);
    }
}

// out(x) = sum_k kernel(k) in(mirror(x + k - R)). Interior blocks read the row in place;
// only blocks within R of an end gather their mirrored samples.
template <int R>
void direct_row(const float* kernel, const float* in, float* out, int n) {
    float gathered[direct_block + 2 * R];
    for (int x0 = 0; x0 < n; x0 += direct_block) {
        const float* src = gathered;
        if (x0 - R >= 0 && x0 + direct_block + R <= n) {
            src = in + x0 - R;
        } else {
            for (int i = 0; i < direct_block + 2 * R; ++i)
                gathered[i] = in[mirror_index(x0 - R + i, n)];
        }
        const float* taps[2 * R + 1];
        for (int k = 0; k <= 2 * R; ++k) taps[k] = src + k;
        direct_sums<R>(kernel, taps, out + x0, std::min(direct_block, n - x0));
    }
}

// Row y of the vertical pass: the same sums down the columns, whole rows as lanes.
template <int R>
void direct_column_row(const float* kernel, const float* in, float* out, int width, int height,
                       int y) {
    const float* rows[2 * R + 1];
    for (int k = 0; k <= 2 * R; ++k)
        rows[k] = in + static_cast<Offset>(mirror_index(y + k - R, height)) * width;
    float* o = out + static_cast<Offset>(y) * width;
    for (int x0 = 0; x0 < width; x0 += direct_block) {
        const float* taps[2 * R + 1];
        for (int k = 0; k <= 2 * R; ++k) taps[k] = rows[k] + x0;
        direct_sums<R>(kernel, taps, o + x0, std::min(direct_block, width - x0));
    }
}

// Calls f(std::integral_constant<int, R>{}) for a kernel of radius R = ceil(4 sigma), which
// is 1 .. 8 for sigma < recursive_sigma_min.
template <typename F>
void dispatch_radius(int radius, F&& f) {
    static_assert(4 * recursive_sigma_min == 8);
    with_constant<1, 2, 3, 4, 5, 6, 7, 8>(radius, f);
}

void direct_blur(const std::vector<float>& kernel, const float* in, float* out, float* work,
                 int width, int height) {
    dispatch_radius(static_cast<int>(kernel.size() / 2), [&](auto radius) {
        constexpr int R = decltype(radius)::value;
        parallel_for_rows(height, width, [&](const RowChunk& c) {
            for (int y = c.y0; y < c.y1; ++y) {
                const Offset off = static_cast<Offset>(y) * width;
                direct_row<R>(kernel.data(), in + off, work + off, width);
            }
        });
        parallel_for_rows(height, width, [&](const RowChunk& c) {
            for (int y = c.y0; y < c.y1; ++y)
                direct_column_row<R>(kernel.data(), work, out, width, height, y);
        });
    });
}

}  // namespace

void gaussian_blur(std::span<const float> plane, int width, int height, double sigma,
                   Plane& out, Plane& scratch) {
    out.resize(plane.size());
    if (sigma > 0.0) scratch.resize(plane.size());
    gaussian_blur(plane, width, height, sigma, std::span<float>(out), std::span<float>(scratch));
}

void gaussian_blur(std::span<const float> plane, int width, int height, double sigma,
                   std::span<float> out, std::span<float> scratch) {
    if (!(sigma > 0.0) || plane.empty()) {
        std::copy(plane.begin(), plane.end(), out.begin());
        return;
    }
    if (sigma < recursive_sigma_min) {
        direct_blur(sampled_kernel(sigma), plane.data(), out.data(), scratch.data(), width, height);
        return;
    }
    const Modal m = modal_coefficients(sigma);
    recursive_rows(m, plane.data(), scratch.data(), out.data(), width, height);
    recursive_columns(m, scratch.data(), out.data(), width, height);
}

std::vector<float> gaussian_blur(std::span<const float> plane, int width, int height,
                                 double sigma) {
    Plane out, scratch;
    gaussian_blur(plane, width, height, sigma, out, scratch);
    return {out.begin(), out.end()};
}

std::vector<float> gaussian_blur_line(std::span<const float> line, double sigma) {
    std::vector<float> out(line.begin(), line.end());
    if (!(sigma > 0.0) || line.empty()) return out;
    const int n = static_cast<int>(line.size());
    if (sigma < recursive_sigma_min) {
        const std::vector<float> kernel = sampled_kernel(sigma);
        dispatch_radius(static_cast<int>(kernel.size() / 2), [&](auto radius) {
            direct_row<decltype(radius)::value>(kernel.data(), line.data(), out.data(), n);
        });
    } else {
        const Modal m = modal_coefficients(sigma);
        causal_pass<1>(m, line.data(), 1, n, out.data());
        anticausal_pass<1>(m, line.data(), 1, n, out.data());
    }
    return out;
}

}  // namespace hdrtone
