// SPDX-License-Identifier: MIT
// OpenEXR headers: the magic number, the version field and its flags, then per part a list of
// attributes (name NUL, type NUL, int32 size, value) ended by an empty name; a multi-part
// file's list of headers ends with one more empty name. Every size is checked against the
// bytes present before it is used.

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "io/bytes.hpp"
#include "io/exr.hpp"

namespace hdrtone::io {

bool sniff_exr(std::span<const unsigned char> head) {
    return head.size() >= 4 && head[0] == 0x76 && head[1] == 0x2f && head[2] == 0x31 && head[3] == 0x01;
}

namespace exr {

std::string compression_name(int c) {
    static const char* names[] = {"NONE", "RLE", "ZIPS", "ZIP", "PIZ", "PXR24", "B44", "B44A",
                                  "DWAA", "DWAB", "HTJ2K256", "HTJ2K32"};
    if (c >= 0 && c < 12) return names[c];
    if (c == 12) return "ZSTD";
    return "number " + std::to_string(c);
}

std::string pixel_type_name(PixelType t) {
    switch (t) {
        case PixelType::uint: return "UINT";
        case PixelType::half: return "HALF";
        case PixelType::float32: return "FLOAT";
    }
    return "?";
}

namespace {

std::string number(double v) {
    char buf[32];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, end);
}

std::string box_text(const Box& b) {
    return "(" + std::to_string(b.x_min) + " " + std::to_string(b.y_min) + ") - (" +
           std::to_string(b.x_max) + " " + std::to_string(b.y_max) + ")";
}

class Reader {
public:
    explicit Reader(const Input& in) : in_(in) {}

    std::size_t pos() const { return pos_; }
    void seek(std::size_t p) { pos_ = p; }
    [[noreturn]] void fail(std::size_t at, const std::string& m) const { in_.fail_binary(at, m); }

    // A NUL-terminated string of at most `max` characters.
    std::string cstring(std::size_t max, const char* what) {
        const std::size_t start = pos_;
        const auto* d = in_.data();
        std::size_t end = pos_;
        while (end < in_.size() && d[end] != 0 && end - start <= max) ++end;
        if (end >= in_.size()) fail(start, std::string("the header does not end: expected the NUL ending the ") + what + ", got end of file");
        if (end - start > max)
            fail(start, std::string("expected the ") + what + " (at most " + std::to_string(max) +
                            " characters, NUL-terminated), got a longer one");
        pos_ = end + 1;
        return std::string(reinterpret_cast<const char*>(d) + start, end - start);
    }

    bool at_nul() const { return pos_ < in_.size() && in_.data()[pos_] == 0; }
    bool at_end() const { return pos_ >= in_.size(); }

    std::int32_t i32(const char* what) {
        if (in_.size() - pos_ < 4 || pos_ > in_.size())
            fail(pos_, std::string("expected the ") + what + " (4 bytes), got end of file");
        const auto v = static_cast<std::int32_t>(load_le32(in_.data() + pos_));
        pos_ += 4;
        return v;
    }

    const Input& in() const { return in_; }

private:
    const Input& in_;
    std::size_t pos_ = 0;
};

// A value of an attribute: its bytes, checked for the size its type needs.
struct Value {
    const unsigned char* data;
    std::size_t size;
    std::size_t at;
};

void need_size(const Reader& r, const Value& v, std::size_t size, const std::string& name, const std::string& type) {
    if (v.size != size)
        r.fail(v.at, "attribute " + quote(name) + " of type " + quote(type) + " must have " + std::to_string(size) +
                         " bytes, has " + std::to_string(v.size));
}

float f32(const unsigned char* p) { return std::bit_cast<float>(load_le32(p)); }
std::int32_t s32(const unsigned char* p) { return static_cast<std::int32_t>(load_le32(p)); }

std::vector<Channel> parse_channels(const Reader& r, const Value& v, bool long_names) {
    std::vector<Channel> out;
    std::size_t p = 0;
    const std::size_t max_name = long_names ? 255 : 31;
    for (;;) {
        if (p >= v.size) r.fail(v.at + p, "channel list does not end with a NUL byte");
        if (v.data[p] == 0) {
            if (p + 1 != v.size) r.fail(v.at + p + 1, "channel list has " + std::to_string(v.size - p - 1) + " bytes after its end");
            break;
        }
        const std::size_t start = p;
        while (p < v.size && v.data[p] != 0) ++p;
        if (p >= v.size) r.fail(v.at + start, "channel name does not end inside the channel list");
        Channel c;
        c.name.assign(reinterpret_cast<const char*>(v.data) + start, p - start);
        if (c.name.size() > max_name) r.fail(v.at + start, "channel name " + quote(c.name) + " is longer than " + std::to_string(max_name) + " characters");
        ++p;
        if (v.size - p < 16) r.fail(v.at + p, "channel " + quote(c.name) + ": expected 16 bytes of type and sampling, got " + std::to_string(v.size - p));
        const std::int32_t type = s32(v.data + p);
        if (type < 0 || type > 2)
            r.fail(v.at + p, "channel " + quote(c.name) + ": pixel type " + std::to_string(type) + " (expected 0 UINT, 1 HALF or 2 FLOAT)");
        c.type = static_cast<PixelType>(type);
        c.p_linear = v.data[p + 4] != 0;
        c.x_sampling = s32(v.data + p + 8);
        c.y_sampling = s32(v.data + p + 12);
        if (c.x_sampling < 1 || c.y_sampling < 1)
            r.fail(v.at + p + 8, "channel " + quote(c.name) + ": sampling " + std::to_string(c.x_sampling) + " x " +
                                     std::to_string(c.y_sampling) + " (expected positive numbers)");
        if (!out.empty() && !(out.back().name < c.name))
            r.fail(v.at + start, "channel " + quote(c.name) + " is not in alphabetical order after " + quote(out.back().name));
        p += 16;
        out.push_back(std::move(c));
    }
    if (out.empty()) r.fail(v.at, "channel list is empty");
    return out;
}

Box parse_box(const Reader& r, const Value& v, const std::string& name) {
    need_size(r, v, 16, name, "box2i");
    Box b{s32(v.data), s32(v.data + 4), s32(v.data + 8), s32(v.data + 12)};
    if (b.x_max < b.x_min || b.y_max < b.y_min)
        r.fail(v.at, name + " " + box_text(b) + " is empty (max below min)");
    return b;
}

// The value of a few attribute types, as exrheader shows them.
std::string value_text(const std::string& type, const Value& v) {
    auto floats = [&](std::size_t n) {
        std::string s;
        for (std::size_t i = 0; i < n && 4 * i + 4 <= v.size; ++i) s += (i ? " " : "") + number(f32(v.data + 4 * i));
        return s;
    };
    if (type == "string") return std::string(reinterpret_cast<const char*>(v.data), v.size);
    if (type == "float" && v.size == 4) return floats(1);
    if (type == "double" && v.size == 8) return number(std::bit_cast<double>(load_le64(v.data)));
    if (type == "int" && v.size == 4) return std::to_string(s32(v.data));
    if ((type == "v2f" && v.size == 8) || (type == "v3f" && v.size == 12) || (type == "box2f" && v.size == 16) ||
        (type == "m33f" && v.size == 36) || (type == "m44f" && v.size == 64))
        return floats(v.size / 4);
    if ((type == "v2i" && v.size == 8) || (type == "box2i" && v.size == 16)) {
        std::string s;
        for (std::size_t i = 0; i < v.size / 4; ++i) s += (i ? " " : "") + std::to_string(s32(v.data + 4 * i));
        return s;
    }
    return std::to_string(v.size) + " bytes";
}

void parse_part(Reader& r, const FileHeader& file, PartHeader& part) {
    const std::size_t max_name = file.long_names ? 255 : 31;
    part.header_at = r.pos();
    bool has_channels = false, has_compression = false, has_data = false, has_display = false, has_order = false;
    bool has_tiles = false;
    std::size_t tiles_at = 0;
    while (!r.at_nul()) {
        if (r.at_end()) r.fail(r.pos(), "the header does not end: expected an attribute or the NUL ending the header, got end of file");
        const std::size_t at = r.pos();
        const std::string name = r.cstring(max_name, "attribute name");
        const std::string type = r.cstring(max_name, "attribute type");
        const std::size_t size_at = r.pos();
        const std::int32_t size = r.i32("attribute size");
        const std::size_t left = r.in().size() - r.pos();
        if (size < 0 || static_cast<std::size_t>(size) > left)
            r.fail(size_at, "attribute " + quote(name) + " claims " + std::to_string(size) + " bytes, " + std::to_string(left) +
                                " are left in the file");
        const Value v{r.in().data() + r.pos(), static_cast<std::size_t>(size), r.pos()};
        r.seek(r.pos() + v.size);
        (void)at;
        auto expect_type = [&](const char* t) {
            if (type != t) r.fail(at, "attribute " + quote(name) + " has type " + quote(type) + ", expected " + t);
        };
        std::string shown;
        if (name == "channels") {
            expect_type("chlist");
            part.channels = parse_channels(r, v, file.long_names);
            has_channels = true;
            shown = std::to_string(part.channels.size()) + " channels";
        } else if (name == "compression") {
            expect_type("compression");
            need_size(r, v, 1, name, type);
            part.compression = v.data[0];
            has_compression = true;
            shown = compression_name(part.compression);
        } else if (name == "dataWindow") {
            expect_type("box2i");
            part.data_window = parse_box(r, v, name);
            has_data = true;
            shown = box_text(part.data_window);
        } else if (name == "displayWindow") {
            expect_type("box2i");
            part.display_window = parse_box(r, v, name);
            has_display = true;
            shown = box_text(part.display_window);
        } else if (name == "lineOrder") {
            expect_type("lineOrder");
            need_size(r, v, 1, name, type);
            if (v.data[0] > 2) r.fail(v.at, "lineOrder " + std::to_string(v.data[0]) + " (expected 0 increasing, 1 decreasing or 2 random)");
            part.line_order = v.data[0];
            has_order = true;
            shown = part.line_order == 0 ? "increasing y" : part.line_order == 1 ? "decreasing y" : "random y";
        } else if (name == "tiles") {
            expect_type("tiledesc");
            need_size(r, v, 9, name, type);
            part.tiling.x_size = load_le32(v.data);
            part.tiling.y_size = load_le32(v.data + 4);
            const int mode = v.data[8] & 0xf, rounding = v.data[8] >> 4;
            if (mode > 2) r.fail(v.at + 8, "tile level mode " + std::to_string(mode) + " (expected 0 one level, 1 mipmap, 2 ripmap)");
            if (rounding > 1) r.fail(v.at + 8, "tile rounding mode " + std::to_string(rounding) + " (expected 0 down or 1 up)");
            part.tiling.level_mode = static_cast<LevelMode>(mode);
            part.tiling.round_up = rounding == 1;
            if (part.tiling.x_size < 1 || part.tiling.y_size < 1 || part.tiling.x_size > 0x7fffffff ||
                part.tiling.y_size > 0x7fffffff)
                r.fail(v.at, "tile size " + std::to_string(part.tiling.x_size) + " x " + std::to_string(part.tiling.y_size) +
                                 " (expected positive sizes below 2^31)");
            has_tiles = true;
            tiles_at = at;
            shown = std::to_string(part.tiling.x_size) + " x " + std::to_string(part.tiling.y_size) + ", " +
                    (mode == 0 ? "one level" : mode == 1 ? "mipmap" : "ripmap") + (mode ? (rounding ? ", round up" : ", round down") : "");
        } else if (name == "chromaticities") {
            expect_type("chromaticities");
            need_size(r, v, 32, name, type);
            auto& c = part.chromaticities;
            double* fields[8] = {&c.red_x, &c.red_y, &c.green_x, &c.green_y, &c.blue_x, &c.blue_y, &c.white_x, &c.white_y};
            for (int i = 0; i < 8; ++i) *fields[i] = f32(v.data + 4 * i);
            part.has_chromaticities = true;
            shown = "red (" + number(c.red_x) + ", " + number(c.red_y) + "), green (" + number(c.green_x) + ", " +
                    number(c.green_y) + "), blue (" + number(c.blue_x) + ", " + number(c.blue_y) + "), white (" +
                    number(c.white_x) + ", " + number(c.white_y) + ")";
        } else if (name == "name" && type == "string") {
            part.name.assign(reinterpret_cast<const char*>(v.data), v.size);
            shown = part.name;
        } else if (name == "type" && type == "string") {
            part.type.assign(reinterpret_cast<const char*>(v.data), v.size);
            shown = part.type;
        } else if (name == "chunkCount" && type == "int") {
            need_size(r, v, 4, name, type);
            part.chunk_count = s32(v.data);
            if (part.chunk_count < 0) r.fail(v.at, "chunkCount " + std::to_string(part.chunk_count) + " is negative");
            part.has_chunk_count = true;
            shown = std::to_string(part.chunk_count);
        } else {
            shown = value_text(type, v);
        }
        part.attributes.emplace_back(name, type + ": " + shown);
    }
    const std::size_t end = r.pos();
    r.seek(end + 1);  // the NUL ending the header
    auto missing = [&](const char* what) { r.fail(end, std::string("the header has no ") + what + " attribute"); };
    if (!has_channels) missing("channels");
    if (!has_compression) missing("compression");
    if (!has_data) missing("dataWindow");
    if (!has_display) missing("displayWindow");
    if (!has_order) part.line_order = 0;  // required by the spec; readers default it
    if (file.multipart && part.type.empty()) missing("type");
    if (file.multipart && !part.has_chunk_count) missing("chunkCount");
    part.tiled = file.multipart ? (part.type == "tiledimage" || part.type == "deeptile") : file.single_tiled;
    if (part.tiled && !has_tiles) missing("tiles");
    (void)tiles_at;
}

}  // namespace

FileHeader parse_header(const Input& in) {
    if (!sniff_exr(in.bytes().first(std::min<std::size_t>(in.size(), 4))))
        in.fail_binary(0, "expected the OpenEXR magic number 76 2f 31 01");
    Reader r(in);
    r.seek(4);
    FileHeader h;
    const auto version = static_cast<std::uint32_t>(r.i32("version field"));
    h.version = static_cast<int>(version & 0xff);
    if (h.version != 2) in.fail_binary(4, "OpenEXR version " + std::to_string(h.version) + " (expected 2)");
    h.single_tiled = version & 0x200;
    h.long_names = version & 0x400;
    h.non_image = version & 0x800;
    h.multipart = version & 0x1000;
    if (version & ~0x1effu) in.fail_binary(4, "unknown flags in the version field: " + std::to_string(version >> 8));
    if (h.non_image && !h.multipart) in.fail_binary(4, "deep data (non-image flag) is not supported");
    if (h.single_tiled && (h.multipart || h.non_image))
        in.fail_binary(4, "the single-part tiled flag is set together with the multi-part or deep flag");
    for (;;) {
        PartHeader part;
        parse_part(r, h, part);
        h.parts.push_back(std::move(part));
        if (!h.multipart) break;
        if (r.at_end()) r.fail(r.pos(), "the header list does not end: expected a NUL after the last header, got end of file");
        if (r.at_nul()) {
            r.seek(r.pos() + 1);
            break;
        }
        if (h.parts.size() >= 100000) r.fail(r.pos(), "more than 100000 parts");
    }
    h.offset_tables_at = r.pos();
    return h;
}

std::vector<std::pair<std::string, std::string>> describe(const FileHeader& h) {
    std::vector<std::pair<std::string, std::string>> f;
    f.emplace_back("version", std::to_string(h.version) + (h.multipart ? ", multi-part" : ", single-part") +
                                  (h.single_tiled ? ", tiled" : "") + (h.long_names ? ", long names" : "") +
                                  (h.non_image ? ", deep data" : ""));
    f.emplace_back("parts", std::to_string(h.parts.size()));
    for (std::size_t i = 0; i < h.parts.size(); ++i) {
        const PartHeader& p = h.parts[i];
        const std::string prefix = h.parts.size() > 1 ? "part " + std::to_string(i) + " " : "";
        for (const auto& c : p.channels) {
            f.emplace_back(prefix + "channel " + c.name,
                           pixel_type_name(c.type) + ", sampling " + std::to_string(c.x_sampling) + " " +
                               std::to_string(c.y_sampling) + (c.p_linear ? ", pLinear" : ""));
        }
        for (const auto& [name, value] : p.attributes)
            if (name != "channels") f.emplace_back(prefix + name, value);
    }
    return f;
}

}  // namespace exr

FileInfo read_exr_info(std::span<const unsigned char> bytes, const std::string& path, const ReadOptions& options) {
    const Input in(bytes, path, options);
    FileInfo info;
    info.format = "exr";
    info.fields = exr::describe(exr::parse_header(in));
    return info;
}

}  // namespace hdrtone::io
