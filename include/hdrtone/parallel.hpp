// SPDX-License-Identifier: MIT
#pragma once
// Row-parallel loops with deterministic chunking: the chunks depend only on the sizes and the
// grain, never on the number of threads, so per-chunk partial results combined in chunk order
// give bit-identical reductions for every thread count.

#include <cstddef>
#include <functional>

namespace hdrtone {

// The number of worker threads parallel loops may use (>= 1). Defaults to the hardware
// concurrency. This only changes speed, never results.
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
// particular order. The first exception thrown by fn is re-thrown after every thread joined.
void parallel_for(int count, const std::function<void(int)>& fn);

// Calls fn(chunk) for every chunk of rows, spread over up to thread_limit() threads. The first
// exception thrown by fn is re-thrown after every thread has joined.
void parallel_for_rows(int height, int width, const std::function<void(const RowChunk&)>& fn);

}  // namespace hdrtone
