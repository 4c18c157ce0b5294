// SPDX-License-Identifier: MIT
// tone_map_file: ToneMapPasses over bands read by a row reader, written by a row writer.

#include "hdrtone/stream.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "core/map.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/stats.hpp"
#include "io/encode.hpp"
#include "io/row_io.hpp"

namespace hdrtone {

namespace {

constexpr std::uint64_t band_pixels = 1 << 18;

// Every band of `in`, handed to f(Image&): from `unused`, the reader that gave the size, when
// it has not been read yet (the first pass), else from a fresh reader.
template <typename F>
void each_band(const std::filesystem::path& in, const ReadOptions& read, int band_rows, StreamResult& result,
               std::unique_ptr<io::RowReader>& unused, F f) {
    std::unique_ptr<io::RowReader> reader = unused ? std::move(unused) : io::open_row_reader(in, read);
    if (!reader || reader->width() != result.width || reader->height() != result.height)
        throw Error(in.string(), "the file changed while it was streamed");
    Image band;
    while (reader->read_rows(band, band_rows) > 0) f(band);
    ++result.passes;
    result.info = reader->info();
    result.read_warnings = reader->warnings();
}

// write_image's rule: no NaN or infinity reaches a file (counted, written as 0).
void finite_in_place(Image& band, std::uint64_t& non_finite) {
    const std::uint64_t bad = io::count_values(band, [](float v) { return !std::isfinite(v); });
    if (bad == 0) return;
    non_finite += bad;
    map_values_in_place(band, [](float v) { return std::isfinite(v) ? v : 0.0f; });
}

}  // namespace

int stream_band_rows(int width) {
    const int chunk = stats_band_rows(width);
    const std::uint64_t rows = band_pixels / (static_cast<std::uint64_t>(chunk) * std::max(1, width));
    return chunk * static_cast<int>(std::max<std::uint64_t>(1, rows));
}

std::uint64_t stream_bytes(int width) {
    // The band (12 B/px) and as much again for the readers' and writers' buffers (file bytes,
    // formatted text, the map's copies), plus the fixed buffers (1 MiB reader windows, 1 MiB
    // stdio buffer, the writers' ring of chunks).
    const std::uint64_t band = static_cast<std::uint64_t>(stream_band_rows(width)) * std::max(1, width) * 12;
    return 3 * band + (std::uint64_t{16} << 20);
}

namespace {

// The streamed job: `make(width, height)` gives the operator's passes (with statistics passes
// first when `statistics`), or nullptr to copy the rows as they are (`copy`, convert_file);
// nullopt when the files cannot be streamed.
std::optional<StreamResult> stream_file(const std::function<std::unique_ptr<ToneMapPasses>(int, int)>& make, bool statistics,
                                        const std::filesystem::path& in, const std::filesystem::path& out,
                                        const ReadOptions& read, const WriteOptions& write, bool copy) {
    const Format* format = write.format.empty() ? &format_for_path(out) : find_format(write.format);
    if (!format || !format->row_writer) return std::nullopt;
    // A copy keeps the whole-image writer's choices, which see every value first: PNG's grey
    // or palette forms, PFM's "Pf" for grey images (a grey file is read whole).
    if (copy && format->ldr) return std::nullopt;
    ReadOptions rows_read = read;
    // Neither bounds the streamed path, whose memory does not grow with the image; the
    // memory limit is checked against stream_bytes below.
    rows_read.max_pixels = std::numeric_limits<std::uint64_t>::max();
    rows_read.max_memory = 0;
    std::unique_ptr<io::RowReader> probe = io::open_row_reader(in, rows_read);
    if (!probe || (copy && probe->grey())) return std::nullopt;
    StreamResult result;
    result.width = probe->width();
    result.height = probe->height();
    // The operator's passes first: their windows of rows (mantiuk08's) count against the limit.
    const std::unique_ptr<ToneMapPasses> passes = make(result.width, result.height);
    const std::uint64_t need = stream_bytes(result.width) + (passes ? passes->work_bytes() : 0);
    if (read.max_memory != 0 && need > read.max_memory) {
        // A small image may fit in memory whole where the streaming buffers do not; and where
        // neither fits but streaming saves nothing, the in-memory path words the refusal (the
        // image's size, at its place in the header).
        const std::uint64_t whole = static_cast<std::uint64_t>(result.width) * static_cast<std::uint64_t>(result.height) *
                                    read.bytes_per_pixel;
        if (whole <= read.max_memory || whole <= need) return std::nullopt;
        throw Error(in.string(), "streaming rows " + std::to_string(result.width) + " pixels wide needs about " +
                                     std::to_string(need >> 20) + " MiB, more than the memory limit of " +
                                     std::to_string(read.max_memory >> 20) + " MiB (see --max-memory)");
    }
    const int band_rows = stream_band_rows(result.width);
    std::unique_ptr<io::OutputSink> sink = io::open_output(out);
    io::RowWriterSetup setup{.width = result.width, .height = result.height, .options = &write, .out = sink.get()};
    const bool needs_max = format->row_writer_needs_max && format->row_writer_needs_max(write);
    std::unique_ptr<io::RowWriter> writer;
    if (!needs_max) {
        writer = format->row_writer(setup);
        if (!writer) return std::nullopt;  // e.g. PFM to a FIFO: the sink leaves nothing behind
    }

    auto prepare_and_map = [&](Image& band) {
        if (!passes) return;
        passes->prepare(band);
        passes->map(band);
    };
    // The statistics passes (none for pointwise operators).
    for (bool more = passes && statistics; more; more = passes->end_pass()) {
        each_band(in, rows_read, band_rows, result, probe, [&](Image& band) {
            passes->prepare(band);
            passes->gather(band);
        });
    }
    if (passes) passes->end_pass();
    std::uint64_t non_finite = 0;
    if (needs_max) {
        // The HDR PPM's #MAX= is the largest value of the result: one more pass, mapping.
        float largest = -std::numeric_limits<float>::infinity();
        each_band(in, rows_read, band_rows, result, probe, [&](Image& band) {
            prepare_and_map(band);
            std::uint64_t ignored = 0;
            finite_in_place(band, ignored);
            if (!band.empty()) largest = std::max(largest, max_value(band));
        });
        if (passes) passes->end_pass();
        setup.max_value = std::isfinite(largest) ? largest : 0.0f;
        writer = format->row_writer(setup);
        if (!writer) return std::nullopt;
    }
    each_band(in, rows_read, band_rows, result, probe, [&](Image& band) {
        prepare_and_map(band);
        finite_in_place(band, non_finite);
        writer->write_rows(band);
    });
    result.write = writer->finish();
    if (non_finite > 0) {
        result.write.warnings.insert(result.write.warnings.begin(),
                                     std::to_string(non_finite) + " NaN or infinite value" +
                                         (non_finite == 1 ? " was" : "s were") + " written as 0");
    }
    sink->commit();
    if (passes) result.report = passes->report();
    return result;
}

}  // namespace

std::optional<StreamResult> tone_map_file(const OperatorSpec& op, const ParamValues& values,
                                          const std::filesystem::path& in, const std::filesystem::path& out,
                                          const ReadOptions& read, const WriteOptions& write) {
    if (!splits(op, values)) return std::nullopt;
    return stream_file([&](int width, int height) { return std::make_unique<ToneMapPasses>(op, values, width, height); },
                       scope_of(op, values) != Scope::pointwise, in, out, read, write, false);
}

std::optional<StreamResult> convert_file(const std::filesystem::path& in, const std::filesystem::path& out,
                                         const ReadOptions& read, const WriteOptions& write) {
    return stream_file([](int, int) { return std::unique_ptr<ToneMapPasses>(); }, false, in, out, read, write, true);
}

}  // namespace hdrtone
