// SPDX-License-Identifier: MIT
// The persistent thread pool behind parallel_for (pbrt-v4's ParallelFor and libvips' threadset
// show the idea: create the workers once, hand them jobs).

#include "hdrtone/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <climits>
#include <cstdint>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace hdrtone {

namespace {

constexpr long grain_pixels = 16384;
std::atomic<int> configured_threads{0};
// True on the pool's workers and on a thread while it runs a job: nested loops run inline.
thread_local bool inside_parallel = false;

// One parallel_for: indices handed out in increasing order; failures keep the lowest index.
struct Job {
    const std::function<void(int)>* fn = nullptr;
    int count = 0;
    std::atomic<int> next{0};
    std::atomic<int> lowest_failure{INT_MAX};
    std::mutex error_mutex;
    std::exception_ptr error;

    void execute() {
        for (;;) {
            const int i = next.fetch_add(1, std::memory_order_relaxed);
            // Indices only grow: once one above a failure comes up, the rest are above it too.
            if (i >= count || i > lowest_failure.load(std::memory_order_relaxed)) return;
            try {
                (*fn)(i);
            } catch (...) {
                std::lock_guard lock(error_mutex);
                if (i < lowest_failure.load(std::memory_order_relaxed)) {
                    lowest_failure.store(i, std::memory_order_relaxed);
                    error = std::current_exception();
                }
            }
        }
    }
};

class Pool {
public:
    ~Pool() { resize(0); }

    // Runs job on `threads` threads: the caller and threads - 1 of the pool's workers. The pool
    // itself has thread_limit() - 1 workers (resized when the limit changed), so loops with few
    // chunks do not shrink it.
    void run(Job& job, int threads, int pool_threads) {
        resize(pool_threads - 1);
        {
            std::lock_guard lock(mutex_);
            job_ = &job;
            participants_ = std::min(threads - 1, static_cast<int>(workers_.size()));
            active_ = participants_;
            ++generation_;
        }
        wake_.notify_all();
        job.execute();
        std::unique_lock lock(mutex_);
        done_.wait(lock, [&] { return active_ == 0; });
        job_ = nullptr;
    }

    // One job at a time; a second caller (another thread of the program) runs inline.
    std::mutex& busy() { return busy_; }

private:
    void resize(int workers) {
        if (static_cast<int>(workers_.size()) == workers) return;
        {
            std::lock_guard lock(mutex_);
            stopping_ = true;
            ++generation_;
        }
        wake_.notify_all();
        for (std::thread& t : workers_) t.join();
        workers_.clear();
        stopping_ = false;
        // A new worker starts from the current generation: a job announced after this (even
        // before the thread first runs) is one it has not seen.
        const std::uint64_t start = generation_;
        for (int w = 0; w < workers; ++w) workers_.emplace_back([this, w, start] { work(w, start); });
    }

    void work(int id, std::uint64_t seen) {
        inside_parallel = true;
        for (;;) {
            Job* job = nullptr;
            {
                std::unique_lock lock(mutex_);
                wake_.wait(lock, [&] { return generation_ != seen; });
                seen = generation_;
                if (stopping_) return;
                if (id >= participants_) continue;
                job = job_;
            }
            job->execute();
            std::lock_guard lock(mutex_);
            if (--active_ == 0) done_.notify_one();
        }
    }

    std::mutex busy_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    std::vector<std::thread> workers_;
    std::uint64_t generation_ = 0;
    bool stopping_ = false;
    Job* job_ = nullptr;
    int participants_ = 0;
    int active_ = 0;
};

Pool& pool() {
    static Pool p;
    return p;
}

void run_inline(int count, const std::function<void(int)>& fn) {
    for (int i = 0; i < count; ++i) fn(i);  // the first failure is the lowest index
}

}  // namespace

int thread_limit() {
    const int configured = configured_threads.load(std::memory_order_relaxed);
    if (configured > 0) return configured;
    return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void set_thread_limit(int threads) { configured_threads.store(std::max(threads, 0), std::memory_order_relaxed); }

int row_chunk_count(int height, int width) {
    if (height <= 0) return 0;
    const long rows_per_chunk = std::max(1L, grain_pixels / std::max(1L, static_cast<long>(width)));
    return static_cast<int>((height + rows_per_chunk - 1) / rows_per_chunk);
}

RowChunk row_chunk(int index, int height, int width) {
    const long rows_per_chunk = std::max(1L, grain_pixels / std::max(1L, static_cast<long>(width)));
    const int y0 = static_cast<int>(std::min<long>(height, index * rows_per_chunk));
    const int y1 = static_cast<int>(std::min<long>(height, y0 + rows_per_chunk));
    return {index, y0, y1};
}

void parallel_for(int count, const std::function<void(int)>& fn) {
    const int limit = thread_limit();
    const int threads = std::min(limit, count);
    if (threads <= 1 || inside_parallel) return run_inline(count, fn);
    Pool& p = pool();
    std::unique_lock busy(p.busy(), std::try_to_lock);
    if (!busy.owns_lock()) return run_inline(count, fn);
    Job job;
    job.fn = &fn;
    job.count = count;
    inside_parallel = true;
    p.run(job, threads, limit);
    inside_parallel = false;
    if (job.error) std::rethrow_exception(job.error);
}

void parallel_for_rows(int height, int width, const std::function<void(const RowChunk&)>& fn) {
    parallel_for(row_chunk_count(height, width), [&](int i) { fn(row_chunk(i, height, width)); });
}

}  // namespace hdrtone
