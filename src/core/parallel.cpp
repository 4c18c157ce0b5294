// SPDX-License-Identifier: MIT
#include "hdrtone/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace hdrtone {

namespace {

constexpr long grain_pixels = 16384;
std::atomic<int> configured_threads{0};

}  // namespace

int thread_limit() {
    int configured = configured_threads.load(std::memory_order_relaxed);
    if (configured > 0) return configured;
    return std::max(1u, std::thread::hardware_concurrency());
}

void set_thread_limit(int threads) {
    configured_threads.store(std::max(threads, 0), std::memory_order_relaxed);
}

int row_chunk_count(int height, int width) {
    if (height <= 0) return 0;
    long rows_per_chunk = std::max(1L, grain_pixels / std::max(1L, static_cast<long>(width)));
    return static_cast<int>((height + rows_per_chunk - 1) / rows_per_chunk);
}

RowChunk row_chunk(int index, int height, int width) {
    long rows_per_chunk = std::max(1L, grain_pixels / std::max(1L, static_cast<long>(width)));
    int y0 = static_cast<int>(std::min<long>(height, index * rows_per_chunk));
    int y1 = static_cast<int>(std::min<long>(height, y0 + rows_per_chunk));
    return {index, y0, y1};
}

void parallel_for(int count, const std::function<void(int)>& fn) {
    const int threads = std::min(thread_limit(), count);
    if (threads <= 1) {
        for (int i = 0; i < count; ++i) fn(i);
        return;
    }
    std::atomic<int> next{0};
    std::atomic<bool> failed{false};
    std::exception_ptr first_error;
    std::mutex error_mutex;
    auto worker = [&] {
        for (;;) {
            int i = next.fetch_add(1);
            if (i >= count || failed.load()) return;
            try {
                fn(i);
            } catch (...) {
                std::lock_guard lock(error_mutex);
                if (!first_error) first_error = std::current_exception();
                failed = true;
            }
        }
    };
    {
        std::vector<std::jthread> pool;
        pool.reserve(threads - 1);
        for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
        worker();
    }
    if (first_error) std::rethrow_exception(first_error);
}

void parallel_for_rows(int height, int width, const std::function<void(const RowChunk&)>& fn) {
    parallel_for(row_chunk_count(height, width), [&](int i) { fn(row_chunk(i, height, width)); });
}

}  // namespace hdrtone
