// SPDX-License-Identifier: MIT
#pragma once
// Parallel loops over one persistent thread pool, with deterministic chunking and errors.
//
// The pool is created at the first parallel call and resized by set_thread_limit(); a parallel
// call made from inside a parallel loop (or while another thread uses the pool) runs inline.
// Chunks depend only on the sizes, never on the number of threads, and reductions combine one
// partial per chunk in chunk order, so results are bit-identical for every thread count. When
// chunks throw, the exception of the lowest-index failing chunk is the one rethrown (every
// chunk below it has run), so an error message is the same on every run and thread count.
//
//   double sum = hdrtone::parallel_reduce_rows(img.height(), img.width(), 0.0,
//       [&](const hdrtone::RowChunk& c) { double s = 0; /* rows c.y0 .. c.y1 */ return s; },
//       [](double a, double b) { return a + b; });

#include <cstddef>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

namespace hdrtone {

// The number of threads parallel loops use (>= 1), the caller's included. Defaults to the
// hardware concurrency. This only changes speed, never results.
int thread_limit();
void set_thread_limit(int threads);  // threads <= 0 restores the default

struct RowChunk {
    int index;  // chunk number, 0 .. chunk_count - 1
    int y0;     // first row
    int y1;     // one past the last row
};

// How [0, height) is cut into chunks for rows of `width` pixels: about 16k pixels per chunk.
int row_chunk_count(int height, int width);
RowChunk row_chunk(int index, int height, int width);

// Calls fn(i) for every i in [0, count), spread over up to thread_limit() threads, in no
// particular order. If calls throw, every index below the lowest failing one still runs,
// indices above it may be skipped, and that lowest index's exception is rethrown.
void parallel_for(int count, const std::function<void(int)>& fn);

// parallel_for over the row chunks of a height x width image.
void parallel_for_rows(int height, int width, const std::function<void(const RowChunk&)>& fn);

// map(i) for every i in [0, count), then combine(...combine(combine(init, p0), p1)..., p_last)
// in index order: the same result for every thread count.
template <typename T, typename Map, typename Combine>
T parallel_reduce(int count, T init, Map map, Combine combine) {
    std::vector<std::optional<T>> partial(static_cast<std::size_t>(count > 0 ? count : 0));
    parallel_for(count, [&](int i) { partial[static_cast<std::size_t>(i)].emplace(map(i)); });
    for (auto& p : partial) init = combine(std::move(init), std::move(*p));
    return init;
}

// parallel_reduce over the row chunks of a height x width image: map(const RowChunk&) -> T.
template <typename T, typename Map, typename Combine>
T parallel_reduce_rows(int height, int width, T init, Map map, Combine combine) {
    return parallel_reduce(row_chunk_count(height, width), std::move(init),
                           [&](int i) { return map(row_chunk(i, height, width)); }, combine);
}

}  // namespace hdrtone
