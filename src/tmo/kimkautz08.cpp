// SPDX-License-Identifier: MIT
// Kim & Kautz 2008, consistent tone reproduction (operators.md section 2.13).

#include "hdrtone/tmo/kimkautz08.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "core/fast_math.hpp"
#include "hdrtone/parallel.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/operator_decl.hpp"
#include "tmo/splits.hpp"

namespace hdrtone::tmo {

namespace {

// Stats: {mean, min, max of ln(L + delta); the 1st and 99th percentiles of L_d}.
constexpr std::size_t log_mean_at = 0, log_min_at = 1, log_max_at = 2, low_at = 3, high_at = 4;

struct LogStats {
    double sum = 0;  // of ln(L + delta)
    double min = std::numeric_limits<double>::infinity();
    double max = -std::numeric_limits<double>::infinity();
};

// Eqs. 6-8 fixed by the log statistics (inv_two_var_log2e: 1 / (2 sigma^2) times log2 e).
struct Curve {
    double mu, k1, inv_two_var_log2e, c2;
};

constexpr double ln2 = 0.69314718055994531, log2e = 1.4426950408889634;

Curve curve_of(double mu, double log_min, double log_max, const KimKautz08Params& p) {
    const double d0 = log_max - log_min;
    // Eq. 6: the display's log range over the scene's. A flat image (d0 = 0) needs no
    // compression: k1 = 1 makes k2 = 1 everywhere.
    const double k1 = d0 > 0 ? std::log(kimkautz08_display_max / kimkautz08_display_min) / d0 : 1.0;
    const double sigma = d0 / p.c1;
    return {.mu = mu, .k1 = k1, .inv_two_var_log2e = sigma > 0 ? log2e / (2.0 * sigma * sigma) : 0.0, .c2 = p.c2};
}

// ln(l + delta) of a luminance l >= 0, with core/fast_math.hpp's double log2 (2.4e-10 absolute):
// no call, so the loops over a row vectorise.
inline double log_shifted(float l) {
    return fast_math_detail::log2_wide(static_cast<double>(l) + kimkautz08_delta) * ln2;
}

// L_d of a pixel of luminance l (eqs. 7 and 8), before the normalisation, with fast_math's
// double exp2 (1.1e-10 relative): about 5e-10 relative in all, against the float's rounding of
// 6e-8. The exponents are clamped to +-160, where float has 0 and inf either way.
inline float display_luminance(const Curve& c, float l) {
    using fast_math_detail::clamp_exponent, fast_math_detail::exp2_wide;
    const double d = log_shifted(l) - c.mu;
    const double w = exp2_wide(clamp_exponent(-d * d * c.inv_two_var_log2e));
    const double k2 = (1.0 - c.k1) * w + c.k1;
    return static_cast<float>(exp2_wide(clamp_exponent((c.c2 * k2 * d + c.mu) * log2e)));
}

// Blocks of values for the loops over a row: the luminances, then their L_d, each in a plain
// loop (vectorised), then the loop that uses them.
constexpr int block = 256;
inline void luminances(const float* px, int n, float* lum) {
    for (int x = 0; x < n; ++x) lum[x] = pixel_luminance(px + 3 * x);
}
inline void display_luminances(const Curve& c, const float* lum, int n, float* ld) {
    for (int x = 0; x < n; ++x) ld[x] = display_luminance(c, lum[x]);
}

// An order-preserving 32-bit key of a float (as core/select.cpp's), and back.
inline std::uint32_t key_of(float v) {
    const auto b = std::bit_cast<std::uint32_t>(v);
    return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
}
inline float value_of(std::uint32_t key) {
    return std::bit_cast<float>((key & 0x80000000u) ? (key & 0x7fffffffu) : ~key);
}

constexpr int bins = 1 << 16;  // the high, then the low 16 bits of the key
constexpr int coarse_shift = 20, coarse_bins = 1 << (32 - coarse_shift);  // of luminance keys
constexpr std::size_t candidate_limit = std::size_t{1} << 20;  // values collected per rank

// The log statistics and the coarse histogram of luminance keys of a chunk of rows.
struct First {
    LogStats log;
    std::array<std::uint32_t, coarse_bins> coarse;
};

// The exact k-th smallest L_d in two passes of histograms over the keys: the high 16 bits of
// every key, then the low 16 bits of the keys in the bucket holding each rank (computed again
// only for the pixels whose luminance lies in the range of those that fell in it). Whole counts,
// so the slices of rows (one histogram each, reused from band to band) may be any: the same
// values for every thread count and banding, and no copy of the values.
class KimKautz08Gatherer final : public StatsGatherer {
public:
    // The luminance is kept (4 bytes a pixel) during the first pass for images of up to
    // keep_limit pixels, so that the histogram passes run on it instead of reading and decoding
    // the file again; bigger images keep the constant memory of the streamed passes.
    KimKautz08Gatherer(const KimKautz08Params& p, std::uint64_t keep_limit) : params_(p), keep_limit_(keep_limit) {}

    void add_rows(const Image& band) override {
        const int w = band.width();
        const int h = band.height();
        if (pass_ == 0) {
            const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
            float* kept = nullptr;
            if (caching_ && pixels_ + n <= keep_limit_) {
                // One uninitialised block per band: no copies as it grows, no zero-filling.
                cache_.push_back({std::make_unique_for_overwrite<float[]>(n), n});
                kept = cache_.back().values.get();
            } else {
                caching_ = false;
                cache_.clear();
            }
            First f = parallel_reduce_rows(h, w, First{.log = log_, .coarse = {}}, [&](const RowChunk& c) {
                First s{};
                std::vector<float> row(kept ? 0 : static_cast<std::size_t>(w));
                double lg[block];
                for (int y = c.y0; y < c.y1; ++y) {
                    float* lum = kept ? kept + static_cast<std::size_t>(y) * static_cast<std::size_t>(w) : row.data();
                    luminances(band.row(y).data(), w, lum);
                    for (int x0 = 0; x0 < w; x0 += block) {
                        const int m = std::min(block, w - x0);
                        for (int x = 0; x < m; ++x) lg[x] = log_shifted(lum[x0 + x]);
                        for (int x = 0; x < m; ++x) {
                            s.log.sum += lg[x];
                            s.log.min = std::min(s.log.min, lg[x]);
                            s.log.max = std::max(s.log.max, lg[x]);
                            ++s.coarse[key_of(lum[x0 + x]) >> coarse_shift];
                        }
                    }
                }
                return s;
            }, [](First a, const First& b) {
                a.log.sum += b.log.sum;
                a.log.min = std::min(a.log.min, b.log.min);
                a.log.max = std::max(a.log.max, b.log.max);
                for (int i = 0; i < coarse_bins; ++i) a.coarse[i] += b.coarse[i];
                return a;
            });
            log_ = f.log;
            for (int i = 0; i < coarse_bins; ++i) coarse_[i] += f.coarse[i];
            pixels_ += n;
            return;
        }
        const int slices = slice_count();
        parallel_for(slices, [&](int s) {
            const int y0 = static_cast<int>(static_cast<long>(h) * s / slices);
            const int y1 = static_cast<int>(static_cast<long>(h) * (s + 1) / slices);
            std::vector<float> lum(static_cast<std::size_t>(w));
            for (int y = y0; y < y1; ++y) {
                luminances(band.row(y).data(), w, lum.data());
                scan(s, lum.data(), lum.size());
            }
        });
    }

    bool next_pass() override {
        // With the luminance kept, the histogram passes run here on it.
        while (advance()) {
            if (!caching_) return true;
            const int slices = slice_count();
            const std::size_t n = pixels_;
            parallel_for(slices, [&](int s) {
                // The slice's share of the pixels, [i0, i1), over the bands it meets.
                const std::size_t i0 = n * static_cast<std::size_t>(s) / static_cast<std::size_t>(slices);
                const std::size_t i1 = n * static_cast<std::size_t>(s + 1) / static_cast<std::size_t>(slices);
                std::size_t start = 0;
                for (const Kept& k : cache_) {
                    const std::size_t a = std::max(i0, start), z = std::min(i1, start + k.size);
                    if (a < z) scan(s, k.values.get() + (a - start), z - a);
                    start += k.size;
                }
            });
        }
        cache_.clear();
        return false;
    }

    std::vector<double> finish() override {
        if (pixels_ == 0) return std::vector<double>(5, 0.0);
        if (resolved_) return stats_;
        const std::vector<std::uint64_t> low = summed();
        for (int j = 0; j < 2; ++j) {
            const std::uint64_t* h = low.data() + (bucket_of_rank_[j] == bucket_[0] ? 0 : bins);
            std::uint64_t under = below_[j];
            std::uint32_t b = 0;
            while (under + h[b] <= rank_[j]) under += h[b++];
            stats_[low_at + j] = value_of(bucket_of_rank_[j] << 16 | b);
        }
        return stats_;
    }

private:
    // After each pass: sets up the next and returns true, or false when the statistics are known.
    bool advance() {
        if (pass_ == 0) {
            if (pixels_ == 0) return false;
            const double n = static_cast<double>(pixels_);
            stats_ = {log_.sum / n, log_.min, log_.max, 0.0, 0.0};
            curve_ = curve_of(stats_[log_mean_at], log_.min, log_.max, params_);
            // The robust normalisation of Luminance HDR and HDR Toolbox: the 1st and 99th
            // percentiles of L_d, of rank floor(f N).
            for (int j = 0; j < 2; ++j)
                rank_[j] = std::min(pixels_ - 1, static_cast<std::uint64_t>((j == 0 ? 0.01 : 0.99) * n));
            start_histograms(1);
            // A guess of the buckets of the two ranks, to collect their values during the
            // histogram pass and save the second one: L_d at the ends of the coarse bucket of
            // luminance holding the rank (right where the curve is increasing there), one
            // bucket more on each side. Checked after the pass: a miss costs the second pass.
            for (int j = 0; j < 2; ++j) {
                std::uint64_t under = 0;
                std::uint32_t cb = 0;
                while (cb + 1 < coarse_bins && under + coarse_[cb] <= rank_[j]) under += coarse_[cb++];
                const std::uint32_t a = key_of(display_luminance(curve_, value_of(cb << coarse_shift))) >> 16;
                const std::uint32_t z = key_of(display_luminance(curve_, value_of(((cb + 1) << coarse_shift) - 1))) >> 16;
                window_[j] = {std::max(std::min(a, z), 1u) - 1, std::min(std::max(a, z), bins - 2u) + 1};
            }
            const std::size_t slices = hist_.size() / bins;
            candidates_.assign(2 * slices, {});
            cap_ = candidate_limit / slices;
            low_l_.assign(hist_.size(), std::numeric_limits<float>::infinity());
            high_l_.assign(hist_.size(), -std::numeric_limits<float>::infinity());
            pass_ = 1;
            return true;
        }
        if (pass_ == 1) {
            const std::vector<std::uint64_t> high = summed();
            for (int j = 0; j < 2; ++j) {
                std::uint64_t under = 0;
                std::uint32_t b = 0;
                while (under + high[b] <= rank_[j]) under += high[b++];
                bucket_of_rank_[j] = b;
                below_[j] = under;
            }
            bucket_[0] = bucket_of_rank_[0];
            bucket_[1] = bucket_of_rank_[1];
            if (select_from_candidates()) return false;
            // The luminance range of each wanted bucket's pixels, over every slice.
            const std::size_t slices = low_l_.size() / bins;
            for (int j = 0; j < 2; ++j) {
                range_[j] = {std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
                for (std::size_t sl = 0; sl < slices; ++sl) {
                    range_[j][0] = std::min(range_[j][0], low_l_[sl * bins + bucket_[j]]);
                    range_[j][1] = std::max(range_[j][1], high_l_[sl * bins + bucket_[j]]);
                }
            }
            low_l_ = {};
            high_l_ = {};
            start_histograms(bucket_[0] == bucket_[1] ? 1 : 2);
            pass_ = 2;
            return true;
        }
        return false;
    }

    int slice_count() const { return static_cast<int>(hist_.size() / (static_cast<std::size_t>(bins) * tables_)); }

    // One histogram pass over n luminances of slice s (rows in reading order).
    void scan(int s, const float* lum, std::size_t n) {
        std::uint32_t* hist = hist_.data() + static_cast<std::size_t>(s) * bins * tables_;
        if (pass_ == 1) {
            float* lo = low_l_.data() + static_cast<std::size_t>(s) * bins;
            float* hi = high_l_.data() + static_cast<std::size_t>(s) * bins;
            std::vector<float>* cand = &candidates_[2 * static_cast<std::size_t>(s)];
            float ld[block];
            for (std::size_t start = 0; start < n; start += block) {
                const int m = static_cast<int>(std::min<std::size_t>(block, n - start));
                const float* ls = lum + start;
                display_luminances(curve_, ls, m, ld);
                for (int x = 0; x < m; ++x) {
                    const float l = ls[x];
                    const std::uint32_t b = key_of(ld[x]) >> 16;
                    ++hist[b];
                    lo[b] = std::min(lo[b], l);
                    hi[b] = std::max(hi[b], l);
                    for (int j = 0; j < 2; ++j)
                        if (b - window_[j][0] <= window_[j][1] - window_[j][0] && cand[j].size() < cap_)
                            cand[j].push_back(ld[x]);
                }
            }
            return;
        }
        // Only the pixels whose luminance lies in the range that fell in a wanted bucket in the
        // first pass (the same pixels, so none is missed) need their L_d again.
        for (std::size_t i = 0; i < n; ++i) {
            const float l = lum[i];
            if (!(l >= range_[0][0] && l <= range_[0][1]) && !(l >= range_[1][0] && l <= range_[1][1])) continue;
            const std::uint32_t k = key_of(display_luminance(curve_, l));
            for (int t = 0; t < tables_; ++t)
                if (k >> 16 == bucket_[t]) ++hist[t * bins + (k & 0xffffu)];
        }
    }

    // The two percentiles from the values collected during the histogram pass, when each rank's
    // bucket was in its window and none of its values was left out.
    bool select_from_candidates() {
        const std::size_t slices = candidates_.size() / 2;
        for (int j = 0; j < 2; ++j) {
            if (bucket_[j] < window_[j][0] || bucket_[j] > window_[j][1]) return false;
            for (std::size_t sl = 0; sl < slices; ++sl)
                if (candidates_[2 * sl + j].size() >= cap_) return false;
        }
        for (int j = 0; j < 2; ++j) {
            std::vector<float> vs;
            for (std::size_t sl = 0; sl < slices; ++sl)
                for (float v : candidates_[2 * sl + j])
                    if (key_of(v) >> 16 == bucket_[j]) vs.push_back(v);
            const std::size_t r = rank_[j] - below_[j];
            std::nth_element(vs.begin(), vs.begin() + static_cast<long>(r), vs.end());
            stats_[low_at + j] = vs[r];
        }
        candidates_ = {};
        resolved_ = true;
        return true;
    }

    // `tables` zeroed histograms for every slice of rows.
    void start_histograms(int tables) {
        tables_ = tables;
        const int slices = std::clamp(2 * thread_limit(), 1, 16);
        hist_.assign(static_cast<std::size_t>(slices) * bins * tables, 0);
    }
    // The slices' histograms added up: tables_ x bins counts.
    std::vector<std::uint64_t> summed() const {
        const std::size_t size = static_cast<std::size_t>(bins) * tables_;
        std::vector<std::uint64_t> total(size, 0);
        for (std::size_t i = 0; i < hist_.size(); ++i) total[i % size] += hist_[i];
        return total;
    }

    KimKautz08Params params_;
    std::uint64_t keep_limit_;
    int pass_ = 0;
    LogStats log_;
    std::uint64_t pixels_ = 0;
    std::vector<double> stats_;
    Curve curve_{};
    std::array<std::uint64_t, 2> rank_{}, below_{};
    std::array<std::uint32_t, 2> bucket_of_rank_{}, bucket_{};
    int tables_ = 1;
    std::vector<std::uint32_t> hist_;
    // First histogram pass: per slice and bucket, the smallest and largest luminance in it.
    std::vector<float> low_l_, high_l_;
    std::array<std::array<float, 2>, 2> range_{};
    // The first pass's histogram of luminance keys, and the guessed windows of buckets whose
    // values the histogram pass collects (per slice and rank, at most cap_ each).
    std::array<std::uint64_t, coarse_bins> coarse_{};
    std::array<std::array<std::uint32_t, 2>, 2> window_{};
    std::vector<std::vector<float>> candidates_;
    std::size_t cap_ = 0;
    bool resolved_ = false;
    // The first pass's luminance, row-major, band by band, while the image fits in keep_limit_.
    struct Kept {
        std::unique_ptr<float[]> values;
        std::size_t size;
    };
    bool caching_ = true;
    std::vector<Kept> cache_;
};

}  // namespace

std::unique_ptr<StatsGatherer> kimkautz08_gatherer(const KimKautz08Params& params, std::uint64_t keep_limit) {
    return std::make_unique<KimKautz08Gatherer>(params, keep_limit);
}

std::unique_ptr<RowMapper> kimkautz08_mapper(std::span<const double> stats, const KimKautz08Params& params) {
    const Curve c = curve_of(stats[log_mean_at], stats[log_min_at], stats[log_max_at], params);
    const float lo = static_cast<float>(stats[low_at]), hi = static_cast<float>(stats[high_at]);
    return row_mapper([=](Image& band) {
        const float range = hi - lo;
        const int w = band.width();
        parallel_for_rows(band.height(), w, [&](const RowChunk& ch) {
            float lum[block], ld[block];
            for (int y = ch.y0; y < ch.y1; ++y) {
                for (int x0 = 0; x0 < w; x0 += block) {
                    const int m = std::min(block, w - x0);
                    float* px = band.row(y).data() + 3 * static_cast<std::size_t>(x0);
                    luminances(px, m, lum);
                    display_luminances(c, lum, m, ld);
                    for (int x = 0; x < m; ++x) {
                        // A flat L_d (one value for 98 % of the pixels): every pixel at or above it
                        // is white. The colour as map_luminance_curve's with ColorParams{}.
                        const float v = range > 0 ? (ld[x] - lo) / range : (ld[x] >= hi ? 1.0f : 0.0f);
                        detail::recolor(px + 3 * x, lum[x], std::clamp(v, 0.0f, 1.0f), 1.0f);
                    }
                }
            }
        });
        band.set_kind(ImageKind::display_linear);
    });
}

Image kimkautz08(Image image, const KimKautz08Params& params) {
    return map_with_stats(std::move(image), kimkautz08_gatherer(params),
                          [&](std::span<const double> s) { return kimkautz08_mapper(s, params); });
}

}  // namespace hdrtone::tmo
