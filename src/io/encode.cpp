// SPDX-License-Identifier: MIT
#include "io/encode.hpp"

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "hdrtone/parallel.hpp"

namespace hdrtone::io {

std::uint64_t count_out_of_unit_range(const Image& image) {
    return count_values(image, [](float v) { return !(v >= 0.0f && v <= 1.0f); });
}

WriteReport ldr_report(const Image& image, std::string_view format) {
    return ldr_report(count_out_of_unit_range(image), image.value_count(), format);
}

WriteReport ldr_report(std::uint64_t clipped, std::uint64_t values, std::string_view format) {
    WriteReport report;
    report.clipped = clipped;
    if (report.clipped > 0) {
        report.warnings.push_back(std::to_string(report.clipped) + " of " +
                                  std::to_string(values) +
                                  " values were outside [0, 1] and were clipped for the LDR " +
                                  std::string(format) + " output");
    }
    return report;
}

namespace {

// Chunks formatted in parallel into a ring of buffers, and written in order by a thread of
// their own, so that writing (for a file, a copy into the page cache) overlaps formatting
// instead of leaving the other cores idle. Chunk i takes buffer i % slots once chunk i - slots
// has been written; the formatting threads take chunks in increasing order, so the earliest
// unwritten chunk always has its buffer and the ring cannot deadlock.
class ChunkRing {
public:
    ChunkRing(int chunks, int slots) : text_(slots), ready_(chunks, 0) {}

    // The buffer for chunk i, empty, once it is free; nullptr when a chunk failed.
    ChunkText* acquire(int i) {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return failed_ || written_ + slots() > i; });
        if (failed_) return nullptr;
        ChunkText& t = text_[i % slots()];
        t.clear();
        return &t;
    }

    void formatted(int i) { update([&] { ready_[i] = 1; }); }
    void fail() { update([&] { failed_ = true; }); }

    // Writes every chunk in order as it is formatted; returns early when a chunk failed.
    void write_all(ByteSink& out) {
        for (int i = 0; i < static_cast<int>(ready_.size()); ++i) {
            {
                std::unique_lock lock(mutex_);
                changed_.wait(lock, [&] { return failed_ || ready_[i]; });
                if (failed_) return;
            }
            // Unlocked: nothing touches this buffer again before written_ passes i.
            const ChunkText& t = text_[i % slots()];
            out.write({reinterpret_cast<const unsigned char*>(t.data()), t.size()});
            update([&] { written_ = i + 1; });
        }
    }

private:
    int slots() const { return static_cast<int>(text_.size()); }

    template <typename F>
    void update(F f) {
        {
            std::lock_guard lock(mutex_);
            f();
        }
        changed_.notify_all();
    }

    std::vector<ChunkText> text_;
    std::vector<char> ready_;  // per chunk: formatted
    int written_ = 0;          // chunks written, in order
    bool failed_ = false;
    std::mutex mutex_;
    std::condition_variable changed_;
};

}  // namespace

void write_rows(const Image& image, ByteSink& out,
                const std::function<void(int, int, ChunkText&)>& format_rows) {
    const int w = image.width(), h = image.height();
    const int chunks = row_chunk_count(h, w);
    ChunkRing ring(chunks, std::min(chunks, 4 * thread_limit()));
    std::exception_ptr write_error;
    {
        std::jthread writer([&] {
            try {
                ring.write_all(out);
            } catch (...) {
                write_error = std::current_exception();
                ring.fail();
            }
        });
        parallel_for(chunks, [&](int i) {
            ChunkText* t = ring.acquire(i);
            if (!t) return;
            const RowChunk c = row_chunk(i, h, w);
            try {
                format_rows(c.y0, c.y1, *t);
            } catch (...) {
                ring.fail();  // the writer would wait for this chunk for ever
                throw;
            }
            ring.formatted(i);
        });
    }  // joins the writer
    if (write_error) std::rethrow_exception(write_error);
}

}  // namespace hdrtone::io
