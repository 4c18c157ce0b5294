// SPDX-License-Identifier: MIT
// Reading whole files, and writing them atomically (temporary file in the target folder,
// renamed over the target once everything was written).

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>
#include <system_error>
#include <utility>

#include <sys/stat.h>
#include <unistd.h>

#include "hdrtone/color.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "io/encode.hpp"
#include "io/formats.hpp"
#include "io/input.hpp"
#include "io/row_io.hpp"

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

// The temporary files being written, for remove_temporary_files() in a signal handler: fixed
// slots of preallocated bytes, claimed with lock-free atomics (both async-signal-safe). State 0
// is free, 1 claimed (the path is being copied in), 2 registered.
constexpr int temp_slots = 8;
constexpr std::size_t temp_path_bytes = 4096;  // PATH_MAX on Linux
char temp_paths[temp_slots][temp_path_bytes];
std::atomic<int> temp_states[temp_slots];

// The slot holding `path`, or -1 when all are taken or the path is too long (then a signal
// leaves the file behind, as before; the write itself is not refused).
int register_temp(const std::filesystem::path& path) {
    const std::string& text = path.native();
    if (text.size() >= temp_path_bytes) return -1;
    for (int i = 0; i < temp_slots; ++i) {
        int expected = 0;
        if (!temp_states[i].compare_exchange_strong(expected, 1)) continue;
        std::memcpy(temp_paths[i], text.c_str(), text.size() + 1);
        temp_states[i].store(2);
        return i;
    }
    return -1;
}

void unregister_temp(int slot) {
    if (slot >= 0) temp_states[slot].store(0);
}

// `target` with its symbolic links followed to the file they name (which may not exist yet),
// so that replacing it keeps the link a link. Gives up after 40 links (a loop), like the kernel.
std::filesystem::path follow_links(std::filesystem::path target) {
    std::error_code ec;
    for (int i = 0; i < 40 && std::filesystem::is_symlink(std::filesystem::symlink_status(target, ec)); ++i) {
        std::filesystem::path next = std::filesystem::read_symlink(target, ec);
        if (ec) break;
        target = next.is_absolute() ? next : target.parent_path() / next;
    }
    return target;
}

// Whether `target` or a link it goes through names an open file descriptor (/dev/stdout ->
// /proc/self/fd/1): such a target is written through, into the file the descriptor has open,
// even when that is a regular file (`> log`, `>> log` must not be replaced by a new file).
bool names_a_descriptor(std::filesystem::path target) {
    auto is_fd = [](const std::string& p) {
        return p.starts_with("/dev/fd/") || p.starts_with("/proc/self/fd/") ||
               (p.starts_with("/proc/") && p.find("/fd/") != std::string::npos);
    };
    std::error_code ec;
    for (int i = 0; i < 40; ++i) {
        if (is_fd(target.lexically_normal().string())) return true;
        if (!std::filesystem::is_symlink(std::filesystem::symlink_status(target, ec))) return false;
        std::filesystem::path next = std::filesystem::read_symlink(target, ec);
        if (ec) return false;
        target = next.is_absolute() ? next : target.parent_path() / next;
    }
    return false;
}

// A file written under a temporary name next to the target; commit() renames it over the
// target, keeping the old target's permission bits. Destroyed without commit(), it removes the
// temporary file. A target that exists and is not a regular file (a FIFO, a character device
// such as /dev/null), and /dev/stdout whatever it has open, is written through: no temporary
// file, no rename, appending (O_APPEND) so that a redirection with >> keeps what it holds.
class AtomicFileSink final : public io::OutputSink {
public:
    explicit AtomicFileSink(const std::filesystem::path& target) : name_(target.string()), target_(target) {
        std::error_code ec;
        const auto status = std::filesystem::status(target, ec);
        if (!ec && std::filesystem::exists(status) && !std::filesystem::is_directory(status) &&
            (!std::filesystem::is_regular_file(status) || names_a_descriptor(std::filesystem::absolute(target, ec)))) {
            // Opened by the name as given: the kernel follows /dev/stdout -> /proc/self/fd/1 ->
            // "pipe:[...]", which read_symlink cannot.
            file_ = std::fopen(target.c_str(), "ab");
            if (!file_) throw Error(name_, "cannot open the output file: " + errno_text(errno));
            direct_ = true;
            return;
        }
        target_ = follow_links(target);
        std::filesystem::path dir = target_.parent_path();
        std::random_device rd;
        // One short pattern whatever OUT's name ('.hdrtone-*.tmp' finds leftovers after a
        // SIGKILL), so OUT names up to NAME_MAX (255 bytes) work.
        for (int attempt = 0; attempt < 16 && !file_; ++attempt) {
            char name[32];
            std::snprintf(name, sizeof name, ".hdrtone-%08x.tmp", rd());
            temp_ = dir / name;
            // Registered before it exists: a signal right after the creation still removes it.
            slot_ = register_temp(temp_);
            file_ = std::fopen(temp_.c_str(), "wbx");
            const int e = errno;
            if (!file_) unregister_temp(std::exchange(slot_, -1));
            errno = e;
            if (!file_ && errno != EEXIST) break;
        }
        if (!file_) {
            throw Error(name_, "cannot create the output file: " + errno_text(errno));
        }
        if (std::filesystem::is_regular_file(status)) {
            // Replacing a file keeps its permission bits (a chmod 600 file stays 600).
            const auto mode = static_cast<::mode_t>(status.permissions()) & 07777;
            if (::fchmod(::fileno(file_), mode) != 0) {
                const int e = errno;
                discard();
                throw Error(name_, "cannot set the permissions of the output file: " + errno_text(e));
            }
        }
        std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
    }
    ~AtomicFileSink() override { discard(); }
    void write(std::span<const unsigned char> b) override {
        if (b.empty()) return;
        if (std::fwrite(b.data(), 1, b.size(), file_) != b.size()) {
            throw Error(name_, "cannot write the output file: " + errno_text(errno));
        }
    }
    bool seekable() const override { return !direct_; }
    void write_at(std::uint64_t offset, std::span<const unsigned char> b) override {
        if (direct_) throw std::logic_error("write_at on an output written through");
        if (::fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0)
            throw Error(name_, "cannot seek in the output file: " + errno_text(errno));
        write(b);
        if (::fseeko(file_, 0, SEEK_END) != 0) throw Error(name_, "cannot seek in the output file: " + errno_text(errno));
    }
    void commit() override {
        int failed = std::fflush(file_) != 0 || std::ferror(file_);
        int e = errno;
        failed |= std::fclose(file_) != 0;
        if (failed && !e) e = errno;
        file_ = nullptr;
        if (failed) throw Error(name_, "cannot write the output file: " + errno_text(e));
        committed_ = true;
        if (direct_) return;
        std::error_code ec;
        std::filesystem::rename(temp_, target_, ec);
        unregister_temp(std::exchange(slot_, -1));
        if (ec) {
            committed_ = false;
            throw Error(name_, "cannot replace the output file: " + ec.message());
        }
    }

private:
    void discard() noexcept {
        if (file_) std::fclose(file_);
        file_ = nullptr;
        if (!committed_ && !direct_) {
            std::error_code ec;
            std::filesystem::remove(temp_, ec);
        }
        // After the file is gone: a signal in between unlinks a name that no longer exists.
        unregister_temp(std::exchange(slot_, -1));
    }

    std::string name_;  // as given, for messages
    std::filesystem::path target_, temp_;
    std::FILE* file_ = nullptr;
    int slot_ = -1;
    bool direct_ = false;
    bool committed_ = false;
};

// The one place where LDR inputs are decoded to linear: every LDR reader only sets info.ldr.
void apply_input_encoding(LoadedImage& loaded, const ReadOptions& options) {
    if (!loaded.info.ldr) return;
    io::decode_ldr_rows(loaded.image, options);
    io::describe_input_encoding(loaded.info, options);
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

void io::decode_ldr_rows(Image& rows, const ReadOptions& options) {
    rows.set_kind(ImageKind::display_encoded);  // code / max, as stored
    if (options.input_encoding != InputEncoding::srgb) return;
    rows.set_kind(ImageKind::scene_linear);
    parallel_for_rows(rows.height(), rows.width(), [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y)
            for (float& v : rows.row(y)) v = decode_srgb(v);
    });
}

void io::describe_input_encoding(FileInfo& info, const ReadOptions& options) {
    if (info.ldr && options.input_encoding == InputEncoding::srgb)
        info.fields.emplace_back("input encoding", "sRGB (decoded to linear)");
}

std::unique_ptr<io::OutputSink> io::open_output(const std::filesystem::path& target) {
    return std::make_unique<AtomicFileSink>(target);
}

void remove_temporary_files() noexcept {
    for (int i = 0; i < temp_slots; ++i)
        if (temp_states[i].load() == 2) ::unlink(temp_paths[i]);
}

std::vector<unsigned char> read_file(const std::filesystem::path& path, std::uint64_t max_bytes) {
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
    try {
        auto size = std::filesystem::is_regular_file(status) ? std::filesystem::file_size(path, ec) : 0;
        if (!ec && size > 0) {
            bytes.resize(size);
            std::size_t got = std::fread(bytes.data(), 1, size, f);
            bytes.resize(got);
        }
        // Pipes and devices (or files that grew): the rest in blocks, up to the limit, so that
        // /dev/zero is refused instead of filling the memory.
        read_stream(f, name, max_bytes, bytes);
    } catch (...) {
        std::fclose(f);
        throw;
    }
    std::fclose(f);
    return bytes;
}

void read_stream(std::FILE* f, const std::string& name, std::uint64_t max_bytes,
                 std::vector<unsigned char>& bytes) {
    if (max_bytes == 0) max_bytes = std::numeric_limits<std::uint64_t>::max();
    unsigned char block[65536];
    try {
        for (std::size_t n; (n = std::fread(block, 1, sizeof block, f)) > 0;) {
            if (bytes.size() + n > max_bytes) {
                throw Error(name, "more than " + std::to_string(max_bytes) +
                                      " bytes (the memory limit) in an input that is not a regular file; refusing");
            }
            bytes.insert(bytes.end(), block, block + n);
        }
    } catch (const std::bad_alloc&) {
        throw Error(name, "out of memory while reading the file (" + std::to_string(bytes.size()) + " bytes read)");
    }
    if (std::ferror(f)) throw Error(name, "cannot read: " + errno_text(errno));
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
    // The whole-file path of the format the first bytes name, if it has one (e.g. PFM: the
    // raster goes straight from the file into the image; fresh memory costs a page fault per
    // 4 KiB, so not holding a copy of the file halves the cost of reading one). The head is read
    // once here, so other formats' files are not opened by every fast path in turn.
    unsigned char head_bytes[64];
    std::size_t head_size = 0;
    std::error_code ec;  // only regular files: peeking at a pipe would consume its bytes
    if (std::FILE* f = std::filesystem::is_regular_file(path, ec) ? std::fopen(path.c_str(), "rb") : nullptr) {
        head_size = std::fread(head_bytes, 1, sizeof head_bytes, f);
        std::fclose(f);
    }
    const std::span<const unsigned char> head(head_bytes, head_size);
    for (const Format& f : formats()) {
        if (!f.read_file || head.empty() || !f.sniff(head)) continue;
        if (auto loaded = f.read_file(path, options)) {
            apply_input_encoding(*loaded, options);
            return std::move(*loaded);
        }
    }
    return decode_image(read_file(path, options.max_memory), path.string(), options);
}

std::optional<LdrCodes> read_8bit_codes(const std::filesystem::path& path, const ReadOptions& options) {
    const std::vector<unsigned char> bytes = read_file(path, options.max_memory);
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

void write_file(const std::filesystem::path& path, std::span<const unsigned char> bytes) {
    AtomicFileSink sink(path);
    sink.write(bytes);
    sink.commit();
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
