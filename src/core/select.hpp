// SPDX-License-Identifier: MIT
#pragma once
// Order statistics of a plane of floats (percentiles of luminance and of log luminance), shared
// by the operators that normalise their result to a display white or black point.

#include <cstddef>
#include <span>

namespace hdrtone {

// The k-th smallest value (k < size), as std::nth_element would give it, without a copy of the
// whole plane and the same for every thread count.
float kth_smallest(std::span<const float> values, std::size_t k);
// The same for several ranks (each below size) at once: out[j] is the ks[j]-th smallest; one
// histogram pass and one collecting pass for all of them.
void kth_smallest(std::span<const float> values, std::span<const std::size_t> ks, std::span<float> out);

// The value of rank floor(q (size - 1)) of a non-empty plane, q in [0, 1].
float quantile(std::span<const float> values, double q);
// The same for several q at once (out[j] for qs[j]), by one kth_smallest call: one histogram
// and one collecting pass for all of them.
void quantiles(std::span<const float> values, std::span<const double> qs, std::span<float> out);

}  // namespace hdrtone
