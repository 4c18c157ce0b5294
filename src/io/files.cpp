// SPDX-License-Identifier: MIT
// Reading whole files, and writing them atomically (temporary file in the target folder,
// renamed over the target once everything was written).

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <system_error>

#include "hdrtone/color.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "io/encode.hpp"
#include "io/formats.hpp"
#include "io/input.hpp"

namespace hdrtone {

namespace {

std::string errno_text(int e) { return std::strerror(e); }

class VectorSink final : public ByteSink {
public:
    explicit VectorSink(std::vector<unsigned char>& bytes) : bytes_(bytes) {}
    void write(std::span<const unsigned char> b) override { bytes_.insert(bytes_.end(), b.begin(), b.end()); }

private:
    std::vector<unsigned char>& bytes_;
};

// A file written under a temporary name next to the target; commit() renames it over the
// target. Destroyed without commit(), it removes the temporary file.
class AtomicFileSink final : public ByteSink {
public:
    explicit AtomicFileSink(const std::filesystem::path& target) : target_(target) {
        std::filesystem::path dir = target.parent_path();
        std::random_device rd;
        for (int attempt = 0; attempt < 16 && !file_; ++attempt) {
            char name[64];
            std::snprintf(name, sizeof name, ".%08x%08x.hdrtone-tmp", rd(), rd());
            temp_ = dir / (target.filename().string() + name);
            file_ = std::fopen(temp_.c_str(), "wbx");
            if (!file_ && errno != EEXIST) break;
        }
        if (!file_) {
            throw Error(target.string(), "cannot create the output file: " + errno_text(errno));
        }
        std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
    }
    ~AtomicFileSink() override {
        if (file_) std::fclose(file_);
        if (!committed_) {
            std::error_code ec;
            std::filesystem::remove(temp_, ec);
        }
    }
    void write(std::span<const unsigned char> b) override {
        if (b.empty()) return;
        if (std::fwrite(b.data(), 1, b.size(), file_) != b.size()) {
            throw Error(target_.string(), "cannot write the output file: " + errno_text(errno));
        }
    }
    void commit() {
        int failed = std::fflush(file_) != 0 || std::ferror(file_);
        int e = errno;
        failed |= std::fclose(file_) != 0;
        if (failed && !e) e = errno;
        file_ = nullptr;
        if (failed) throw Error(target_.string(), "cannot write the output file: " + errno_text(e));
        std::error_code ec;
        std::filesystem::rename(temp_, target_, ec);
        if (ec) throw Error(target_.string(), "cannot replace the output file: " + ec.message());
        committed_ = true;
    }

private:
    std::filesystem::path target_, temp_;
    std::FILE* file_ = nullptr;
    bool committed_ = false;
};

// The one place where LDR inputs are decoded to linear: every LDR reader only sets info.ldr.
void apply_input_encoding(LoadedImage& loaded, const ReadOptions& options) {
    if (!loaded.info.ldr) return;
    Image& img = loaded.image;
    img.set_kind(ImageKind::display_encoded);  // code / max, as stored
    if (options.input_encoding != InputEncoding::srgb) return;
    img.set_kind(ImageKind::scene_linear);
    parallel_for_rows(img.height(), img.width(), [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y)
            for (float& v : img.row(y)) v = decode_srgb(v);
    });
    loaded.info.fields.emplace_back("input encoding", "sRGB (decoded to linear)");
}

// No NaN or infinity reaches a file: every writer gets finite values. Non-finite values are
// written as 0 and counted in one warning. `image` is returned as it is when it is all finite.
const Image& finite_values(const Image& image, Image& copy, WriteReport& report) {
    const std::uint64_t bad = io::count_values(image, [](float v) { return !std::isfinite(v); });
    if (bad == 0) return image;
    copy = image;
    for (float& v : copy.values())
        if (!std::isfinite(v)) v = 0.0f;
    report.warnings.push_back(std::to_string(bad) + " NaN or infinite value" + (bad == 1 ? " was" : "s were") +
                              " written as 0");
    return copy;
}

// format.write with finite values, its warnings after the one about non-finite values.
WriteReport write_finite(const Format& format, const Image& image, const WriteOptions& options,
                         ByteSink& sink) {
    if (image.kind() == ImageKind::display_linear && (format.ldr || options.range == Range::ldr)) {
        throw UsageError("the image holds display-linear values (a tone mapper's result before the display "
                         "transfer): encode them first, e.g. hdrtone::to_display(image, hdrtone::Encoding{}) "
                         "for sRGB, or they are written as they are and look dark");
    }
    WriteReport before;
    Image copy;
    const Image& finite = finite_values(image, copy, before);
    WriteReport report = format.write(finite, options, sink);
    report.warnings.insert(report.warnings.begin(), before.warnings.begin(), before.warnings.end());
    return report;
}

}  // namespace

std::vector<unsigned char> read_file(const std::filesystem::path& path) {
    const std::string name = path.string();
    std::error_code ec;
    auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) {
        throw Error(name, "cannot open: " + (ec ? ec.message() : std::string("no such file")));
    }
    if (std::filesystem::is_directory(status)) throw Error(name, "cannot read: it is a directory");
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error(name, "cannot open: " + errno_text(errno));
    std::vector<unsigned char> bytes;
    auto size = std::filesystem::is_regular_file(status) ? std::filesystem::file_size(path, ec) : 0;
    if (!ec && size > 0) {
        bytes.resize(size);
        std::size_t got = std::fread(bytes.data(), 1, size, f);
        bytes.resize(got);
    }
    // Files of unknown size (pipes, devices) or that grew: read the rest in blocks.
    unsigned char block[65536];
    for (std::size_t n; (n = std::fread(block, 1, sizeof block, f)) > 0;) bytes.insert(bytes.end(), block, block + n);
    bool failed = std::ferror(f);
    int e = errno;
    std::fclose(f);
    if (failed) throw Error(name, "cannot read: " + errno_text(e));
    return bytes;
}

LoadedImage decode_image(std::span<const unsigned char> bytes, const std::string& name,
                         const ReadOptions& options) {
    if (bytes.empty()) throw Error(name, FilePosition{0, 0}, "the file is empty");
    auto head = bytes.first(std::min<std::size_t>(bytes.size(), 64));
    for (const Format& f : formats()) {
        if (!f.can_read() || !f.sniff(head)) continue;
        LoadedImage loaded = f.read(bytes, name, options);
        apply_input_encoding(loaded, options);
        return loaded;
    }
    std::string known;
    for (const Format& f : formats())
        if (f.can_read()) known += (known.empty() ? "" : ", ") + std::string(f.name);
    std::string_view start(reinterpret_cast<const char*>(bytes.data()), std::min<std::size_t>(bytes.size(), 8));
    throw Error(name, FilePosition{0, 0},
                "not an image in a known format (" + known + "); it starts with " + io::quote(start));
}

LoadedImage read_image(const std::filesystem::path& path, const ReadOptions& options) {
    // Formats with a whole-file path first (e.g. PFM: the raster goes straight from the file
    // into the image; fresh memory costs a page fault per 4 KiB, so not holding a copy of the
    // file halves the cost of reading one). Each declines files that are not its own.
    for (const Format& f : formats()) {
        if (!f.read_file) continue;
        if (auto loaded = f.read_file(path, options)) {
            apply_input_encoding(*loaded, options);
            return std::move(*loaded);
        }
    }
    return decode_image(read_file(path), path.string(), options);
}

std::optional<LdrCodes> read_8bit_codes(const std::filesystem::path& path, const ReadOptions& options) {
    const std::vector<unsigned char> bytes = read_file(path);
    return io::read_png_codes(bytes, path.string(), options);
}

std::vector<unsigned char> encode_image(const Image& image, const Format& format,
                                        const WriteOptions& options, WriteReport* report) {
    if (!format.can_write()) throw UsageError("hdrtone cannot write " + std::string(format.name) + " files");
    std::vector<unsigned char> bytes;
    VectorSink sink(bytes);
    WriteReport r = write_finite(format, image, options, sink);
    if (report) *report = std::move(r);
    return bytes;
}

WriteReport write_image(const std::filesystem::path& path, const Image& image,
                        const WriteOptions& options) {
    const Format* format = options.format.empty() ? &format_for_path(path) : find_format(options.format);
    if (!format || !format->can_write()) throw UsageError("unknown output format \"" + options.format + "\"");
    AtomicFileSink sink(path);
    WriteReport report = write_finite(*format, image, options, sink);
    sink.commit();
    return report;
}

}  // namespace hdrtone
