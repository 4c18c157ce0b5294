// SPDX-License-Identifier: MIT
// The OpenEXR reader: chooses a part and a layer, maps channels to RGB, reads the part's offset
// table, checks every chunk's header against the block it must hold, then decodes the blocks
// in parallel (they are independent) straight into the image. Only level 0 of mip/rip-mapped
// tiled parts is read.

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>

#include "core/primaries.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"
#include "io/bytes.hpp"
#include "io/exr_plan.hpp"
#include "io/exr_yc.hpp"
#include "io/half.hpp"

namespace hdrtone::io::exr {

namespace {

std::string channel_list(const PartHeader& p) {
    std::string s;
    for (const auto& c : p.channels) s += (s.empty() ? "" : ", ") + c.name;
    return s;
}

// The role of channel `name` in layer `layer` ("" = base layer).
Role role_of(const std::string& name, const std::string& layer) {
    std::string_view n = name;
    if (!layer.empty()) {
        if (n.size() <= layer.size() + 1 || n.substr(0, layer.size()) != layer || n[layer.size()] != '.') return role_none;
        n.remove_prefix(layer.size() + 1);
    } else if (n.find('.') != std::string_view::npos) {
        return role_none;
    }
    if (n == "R") return role_r;
    if (n == "G") return role_g;
    if (n == "B") return role_b;
    if (n == "Y") return role_y;
    if (n == "RY") return role_ry;
    if (n == "BY") return role_by;
    return role_none;
}

bool layer_has_image(const PartHeader& p, const std::string& layer) {
    for (const auto& c : p.channels) {
        const Role r = role_of(c.name, layer);
        if (r == role_r || r == role_g || r == role_b || r == role_y) return true;
    }
    return false;
}

// The layer to read when none is asked for: the base layer, else the first layer (in channel
// order) that has R, G, B or Y channels (Blender's "ViewLayer.Combined").
std::optional<std::string> default_layer(const PartHeader& p) {
    if (layer_has_image(p, "")) return std::string();
    for (const auto& c : p.channels) {
        const auto dot = c.name.rfind('.');
        if (dot == std::string::npos) continue;
        const std::string layer = c.name.substr(0, dot);
        if (layer_has_image(p, layer)) return layer;
    }
    return std::nullopt;
}

bool is_deep(const PartHeader& p) { return p.type == "deepscanline" || p.type == "deeptile"; }

std::size_t choose_part(const Input& in, const FileHeader& h) {
    const std::string& want = in.options().exr.part;
    if (want.empty()) {
        for (std::size_t i = 0; i < h.parts.size(); ++i)
            if (!is_deep(h.parts[i]) && default_layer(h.parts[i])) return i;
        in.fail_binary(h.parts.front().header_at, "no part has R, G, B or Y channels (channels of part 0: " +
                                                      channel_list(h.parts.front()) + ")");
    }
    std::size_t index = 0;
    auto [p, ec] = std::from_chars(want.data(), want.data() + want.size(), index);
    if (ec == std::errc() && p == want.data() + want.size()) {
        if (index >= h.parts.size())
            in.fail_binary(0, "part " + quote(want) + " asked for, the file has " + std::to_string(h.parts.size()) +
                                  (h.parts.size() == 1 ? " part" : " parts"));
        return index;
    }
    std::string names;
    for (std::size_t i = 0; i < h.parts.size(); ++i) {
        if (h.parts[i].name == want) return i;
        names += (i ? ", " : "") + quote(h.parts[i].name);
    }
    in.fail_binary(0, "no part named " + quote(want) + " (parts: " + names + ")");
}

// floor(log2(x)) or ceil(log2(x)) for x >= 1.
int round_log2(std::uint64_t x, bool up) {
    const int f = 63 - std::countl_zero(x);
    return up && (x & (x - 1)) ? f + 1 : f;
}

std::uint64_t level_size(std::uint64_t base, int level, bool up) {
    const std::uint64_t d = std::uint64_t{1} << level;
    const std::uint64_t s = up ? (base + d - 1) / d : base / d;
    return std::max<std::uint64_t>(s, 1);
}

// Chunks of a tiled part over all its levels; `limit` bounds the answer (more: nullopt).
std::optional<std::uint64_t> tile_chunk_count(const PartHeader& p, std::uint64_t limit) {
    const std::uint64_t w = static_cast<std::uint64_t>(p.data_window.width());
    const std::uint64_t h = static_cast<std::uint64_t>(p.data_window.height());
    const Tiling& t = p.tiling;
    auto tiles = [](std::uint64_t size, std::uint64_t tile) { return (size + tile - 1) / tile; };
    int nx = 1, ny = 1;
    if (t.level_mode == LevelMode::mipmap) nx = ny = round_log2(std::max(w, h), t.round_up) + 1;
    if (t.level_mode == LevelMode::ripmap) {
        nx = round_log2(w, t.round_up) + 1;
        ny = round_log2(h, t.round_up) + 1;
    }
    std::uint64_t total = 0;
    for (int ly = 0; ly < ny; ++ly) {
        for (int lx = 0; lx < nx; ++lx) {
            if (t.level_mode != LevelMode::ripmap && lx != ly) continue;
            const std::uint64_t n = tiles(level_size(w, lx, t.round_up), t.x_size) *
                                    tiles(level_size(h, ly, t.round_up), t.y_size);  // < 2^62
            total += n;
            if (total > limit) return std::nullopt;
        }
    }
    return total;
}

// One chunk after its header was checked.
std::size_t raw_size(std::span<const Channel> channels, const BlockShape& s) {
    std::size_t total = 0;
    for (const auto& c : channels) {
        total += static_cast<std::size_t>(sampled_count(s.x0, s.width, c.x_sampling)) *
                 static_cast<std::size_t>(sampled_count(s.y0, s.height, c.y_sampling)) * type_size(c.type);
    }
    return total;
}

// Converts n samples of type t at src into floats at dst, `stride` floats apart.
inline void convert(const unsigned char* src, std::size_t n, PixelType t, float* dst, std::size_t stride) {
    switch (t) {
        case PixelType::half: {
            const float* table = half_table();
            for (std::size_t i = 0; i < n; ++i) dst[i * stride] = table[load_le16(src + 2 * i)];
            break;
        }
        case PixelType::float32:
            for (std::size_t i = 0; i < n; ++i) dst[i * stride] = std::bit_cast<float>(load_le32(src + 4 * i));
            break;
        case PixelType::uint:
            for (std::size_t i = 0; i < n; ++i) dst[i * stride] = static_cast<float>(load_le32(src + 4 * i));
            break;
    }
}

}  // namespace

ReadPlan plan_read(const Input& in, std::uint64_t file_size, const FileBytes& bytes) {
    ReadPlan plan;
    plan.header = parse_header(in);
    const FileHeader& header = plan.header;
    const std::size_t part_index = plan.part_index = choose_part(in, header);
    const PartHeader& part = header.parts[part_index];
    const std::size_t at = part.header_at;

    if (is_deep(part)) in.fail_binary(at, "part " + std::to_string(part_index) + " holds deep data (" + part.type + "), which is not supported");
    if (part.compression < 0 || part.compression > 7)
        in.fail_binary(at, "compression " + compression_name(part.compression) + " is not supported (supported: NONE, RLE, ZIPS, ZIP, PIZ, PXR24, B44, B44A)");
    const auto compression = static_cast<Compression>(part.compression);

    // The layer and the role of each channel.
    std::string layer = in.options().exr.layer;
    if (layer.empty()) {
        layer = default_layer(part).value_or("");
    } else if (!layer_has_image(part, layer)) {
        in.fail_binary(at, "no layer " + quote(layer) + " with R, G, B or Y channels (channels: " + channel_list(part) + ")");
    }
    std::vector<Role> roles;
    bool has_rgb = false, has_y = false, has_chroma = false;
    for (const auto& c : part.channels) {
        roles.push_back(role_of(c.name, layer));
        has_rgb |= roles.back() <= role_b && roles.back() >= role_r;
        has_y |= roles.back() == role_y;
        has_chroma |= roles.back() == role_ry || roles.back() == role_by;
    }
    if (!has_rgb && !has_y) in.fail_binary(at, "no R, G, B or Y channel (channels: " + channel_list(part) + ")");
    const bool yc = !has_rgb && has_chroma;
    if (has_rgb) {
        for (Role& r : roles)
            if (r > role_b) r = role_none;  // Y, RY, BY next to RGB are extra channels
    }

    // Sizes, before anything is allocated.
    const Box& dw = part.data_window;
    in.check_size(static_cast<std::uint64_t>(dw.width()), static_cast<std::uint64_t>(dw.height()), at, false);
    const int width = static_cast<int>(dw.width()), height = static_cast<int>(dw.height());
    for (std::size_t k = 0; k < part.channels.size(); ++k) {
        const Channel& c = part.channels[k];
        if (c.x_sampling == 1 && c.y_sampling == 1) continue;
        if (dw.x_min % c.x_sampling != 0 || dw.y_min % c.y_sampling != 0 || width % c.x_sampling != 0 ||
            height % c.y_sampling != 0)
            in.fail_binary(at, "channel " + quote(c.name) + ": sampling " + std::to_string(c.x_sampling) + " x " +
                                   std::to_string(c.y_sampling) + " does not divide the data window's origin and size");
        if (part.tiled) in.fail_binary(at, "channel " + quote(c.name) + " is subsampled in a tiled part (not allowed)");
    }
    std::uint64_t pixel_bytes = 0;  // over every channel, full resolution
    for (const auto& c : part.channels) pixel_bytes += type_size(c.type);
    if (pixel_bytes > 768)  // 192 FLOAT channels; more would be a lie or not an image
        in.fail_binary(at, std::to_string(part.channels.size()) + " channels need " + std::to_string(pixel_bytes) +
                               " bytes per pixel, more than the 768 supported");

    // Blocks of level 0.
    const int lines = part.tiled ? 0 : lines_per_block(compression);
    std::uint64_t nx = 1, ny = 0, level0 = 0, total_chunks = 0;
    const std::uint64_t table_limit = (file_size - std::min(file_size, header.offset_tables_at)) / 8;
    if (part.tiled) {
        nx = (static_cast<std::uint64_t>(width) + part.tiling.x_size - 1) / part.tiling.x_size;
        ny = (static_cast<std::uint64_t>(height) + part.tiling.y_size - 1) / part.tiling.y_size;
        level0 = nx * ny;
        const auto all = tile_chunk_count(part, table_limit);
        if (!all) in.fail_binary(at, "the tile count of the part does not fit the file: its offset table would be larger than the " + std::to_string(file_size) + " bytes of the file");
        total_chunks = *all;
    } else {
        level0 = total_chunks = (static_cast<std::uint64_t>(height) + lines - 1) / lines;
    }
    if (part.has_chunk_count && static_cast<std::uint64_t>(part.chunk_count) != total_chunks)
        in.fail_binary(at, "chunkCount " + std::to_string(part.chunk_count) + " does not match the " + std::to_string(total_chunks) +
                               " chunks of the part's data window and blocks");
    std::uint64_t table_at = header.offset_tables_at;
    for (std::size_t i = 0; i < part_index; ++i) table_at += 8 * static_cast<std::uint64_t>(header.parts[i].chunk_count);
    if (table_at > file_size || (file_size - table_at) / 8 < total_chunks)
        in.fail_binary(std::min<std::uint64_t>(table_at, file_size),
                       "the offset table of " + std::to_string(total_chunks) + " chunks does not fit in the file");
    std::uint64_t tables_end = header.offset_tables_at;
    for (const auto& p : header.parts) tables_end += 8 * static_cast<std::uint64_t>(p.chunk_count);
    if (!header.multipart) tables_end = table_at + 8 * total_chunks;

    // Check every chunk header.
    const std::size_t prefix = header.multipart ? 4 : 0;
    const std::size_t chunk_header = prefix + (part.tiled ? 20 : 8);
    std::vector<Chunk>& chunks = plan.chunks;
    chunks.resize(level0);
    for (std::uint64_t i = 0; i < level0; ++i) {
        const std::uint64_t entry = table_at + 8 * i;
        const std::uint64_t offset = load_le64(bytes(entry, 8));
        if (offset < tables_end || offset > file_size || file_size - offset < chunk_header)
            in.fail_binary(entry, "offset table entry " + std::to_string(i) + " points to byte " + std::to_string(offset) +
                                      ", outside the chunks of the file (" + std::to_string(tables_end) + " to " + std::to_string(file_size) + ")");
        Chunk& c = chunks[i];
        c.at = offset;
        const unsigned char* p = bytes(offset, chunk_header);
        if (header.multipart && load_le32(p) != part_index)
            in.fail_binary(offset, "chunk " + std::to_string(i) + " belongs to part " + std::to_string(static_cast<std::int32_t>(load_le32(p))) +
                                       ", expected part " + std::to_string(part_index));
        p += prefix;
        if (part.tiled) {
            const std::uint64_t tx = i % nx, ty = i / nx;
            const auto fx = static_cast<std::int32_t>(load_le32(p)), fy = static_cast<std::int32_t>(load_le32(p + 4));
            const auto lx = static_cast<std::int32_t>(load_le32(p + 8)), ly = static_cast<std::int32_t>(load_le32(p + 12));
            if (fx < 0 || fy < 0 || static_cast<std::uint64_t>(fx) != tx || static_cast<std::uint64_t>(fy) != ty || lx != 0 || ly != 0)
                in.fail_binary(offset, "chunk " + std::to_string(i) + " is tile (" + std::to_string(fx) + ", " + std::to_string(fy) + ") of level (" +
                                           std::to_string(lx) + ", " + std::to_string(ly) + "), expected tile (" + std::to_string(tx) + ", " +
                                           std::to_string(ty) + ") of level (0, 0)");
            c.shape.x0 = static_cast<int>(dw.x_min + static_cast<std::int64_t>(tx * part.tiling.x_size));
            c.shape.y0 = static_cast<int>(dw.y_min + static_cast<std::int64_t>(ty * part.tiling.y_size));
            c.shape.width = static_cast<int>(std::min<std::int64_t>(part.tiling.x_size, std::int64_t{dw.x_max} - c.shape.x0 + 1));
            c.shape.height = static_cast<int>(std::min<std::int64_t>(part.tiling.y_size, std::int64_t{dw.y_max} - c.shape.y0 + 1));
        } else {
            const std::int64_t y = dw.y_min + static_cast<std::int64_t>(i) * lines;
            const auto fy = static_cast<std::int32_t>(load_le32(p));
            if (fy != y)
                in.fail_binary(offset, "chunk " + std::to_string(i) + " starts at line " + std::to_string(fy) + ", expected line " + std::to_string(y));
            c.shape.x0 = dw.x_min;
            c.shape.y0 = static_cast<int>(y);
            c.shape.width = width;
            c.shape.height = static_cast<int>(std::min<std::int64_t>(lines, std::int64_t{dw.y_max} - y + 1));
        }
        const auto size = static_cast<std::int32_t>(load_le32(p + chunk_header - prefix - 4));
        c.data = offset + chunk_header;
        if (size < 0 || static_cast<std::uint64_t>(size) > file_size - c.data)
            in.fail_binary(offset, "chunk " + std::to_string(i) + " claims " + std::to_string(size) + " bytes of data, " +
                                       std::to_string(file_size - c.data) + " are left in the file");
        c.size = static_cast<std::size_t>(size);
        c.raw_size = raw_size(part.channels, c.shape);
        if (c.size > c.raw_size || (compression == Compression::none && c.size != c.raw_size))
            in.fail_binary(offset, "chunk " + std::to_string(i) + " has " + std::to_string(c.size) + " bytes of data, its block holds " +
                                       std::to_string(c.raw_size) + " bytes uncompressed");
        // The decoder allocates the block's raw size up front: refuse what the compressed size
        // cannot possibly hold (deflate expands at most 1032:1, RLE 64:1) before it does.
        const std::uint64_t ratio = compression == Compression::rle ? 64 : compression == Compression::zip || compression == Compression::zips ? 1032 : 4096;
        if (c.size < c.raw_size && c.raw_size > ratio * c.size + 4096)
            in.fail_binary(offset, "chunk " + std::to_string(i) + " has " + std::to_string(c.size) + " bytes of " + compression_name(part.compression) +
                                       " data, too few for its " + std::to_string(c.raw_size) + " bytes uncompressed");
    }
    plan.compression = compression;
    plan.layer = layer;
    plan.roles = roles;
    plan.has_rgb = has_rgb;
    plan.yc = yc;
    plan.width = width;
    plan.height = height;
    // Zero-filled only when some value is not written by the blocks (a missing R, G or B, or
    // chroma): the fill costs as much as a fast decode.
    bool full[3] = {false, false, false};
    for (std::size_t k = 0; k < part.channels.size(); ++k) {
        const Channel& ch = part.channels[k];
        if (roles[k] != role_none && (ch.x_sampling != 1 || ch.y_sampling != 1)) plan.subsampled = true;
        if (ch.x_sampling != 1 || ch.y_sampling != 1) continue;
        if (roles[k] >= role_r && roles[k] <= role_b) full[roles[k]] = true;
        if (roles[k] == role_y && !has_rgb && !yc) full[0] = full[1] = full[2] = true;  // G, copied to R and B
    }
    plan.every_value = full[0] && full[1] && full[2];
    bool rgb_half = !yc;
    int rgb_count[3] = {0, 0, 0};
    for (std::size_t k = 0; k < part.channels.size(); ++k) {
        if (roles[k] < role_r || roles[k] > role_b) continue;
        ++rgb_count[roles[k]];
        const Channel& ch = part.channels[k];
        rgb_half = rgb_half && ch.type == PixelType::half && ch.x_sampling == 1 && ch.y_sampling == 1;
    }
    plan.rgb_half = rgb_half && rgb_count[0] == 1 && rgb_count[1] == 1 && rgb_count[2] == 1;
    return plan;
}

std::optional<std::string> decode_chunk(const ReadPlan& plan, const Chunk& c, std::span<const unsigned char> packed,
                                        float* rows, int y_origin) {
    const PartHeader& part = plan.part();
    const Box& dw = part.data_window;
    thread_local std::vector<unsigned char> buffer;
    std::span<const unsigned char> raw;
    if (c.size == c.raw_size) {
        raw = packed;  // stored uncompressed (also when compressing did not help)
    } else {
        try {
            if (buffer.size() < c.raw_size) buffer.resize(c.raw_size);
            decompress_block(plan.compression, packed, std::span(buffer.data(), c.raw_size), part.channels, c.shape);
        } catch (const CodecError& e) {
            return e.what();
        } catch (const std::bad_alloc&) {
            return "out of memory";
        }
        raw = std::span(buffer.data(), c.raw_size);
    }
    const std::size_t row_floats = 3 * static_cast<std::size_t>(plan.width);
    const unsigned char* p = raw.data();
    for (int y = c.shape.y0; y < c.shape.y0 + c.shape.height; ++y) {
        float* dst = rows + static_cast<std::size_t>(y - dw.y_min - y_origin) * row_floats + 3 * static_cast<std::size_t>(c.shape.x0 - dw.x_min);
        // The usual case, R, G and B all HALF at full resolution: one sequential pass that
        // writes whole pixels, instead of three strided passes over the row.
        const unsigned char* rgb[3] = {nullptr, nullptr, nullptr};
        for (std::size_t k = 0; k < part.channels.size(); ++k) {
            const Channel& ch = part.channels[k];
            if (y % ch.y_sampling != 0) continue;
            const std::size_t n = static_cast<std::size_t>(sampled_count(c.shape.x0, c.shape.width, ch.x_sampling));
            const Role r = plan.roles[k];
            if (plan.rgb_half && r >= role_r && r <= role_b) {
                rgb[r] = p;
            } else if (r != role_none) {
                const int slot = r == role_y ? 1 : r == role_ry ? 0 : r == role_by ? 2 : r;
                convert(p, n, ch.type, dst + slot, 3 * static_cast<std::size_t>(ch.x_sampling));
            }
            p += n * type_size(ch.type);
        }
        if (plan.rgb_half) {
            const float* table = half_table();
            const unsigned char *r = rgb[0], *g = rgb[1], *b = rgb[2];
            for (int x = 0; x < c.shape.width; ++x) {
                dst[3 * x] = table[load_le16(r + 2 * x)];
                dst[3 * x + 1] = table[load_le16(g + 2 * x)];
                dst[3 * x + 2] = table[load_le16(b + 2 * x)];
            }
        }
    }
    return std::nullopt;
}

std::string block_error(const ReadPlan& plan, std::size_t index, const std::string& what) {
    const Chunk& c = plan.chunks[index];
    return compression_name(plan.part().compression) + " block " + std::to_string(index) + " (" +
           (plan.part().tiled ? "tile" : "lines from " + std::to_string(c.shape.y0)) + "): " + what;
}

void finish_rows(Image& img, const ReadPlan& plan, const std::string& path, const ReadOptions& options,
                 std::vector<std::string>* warnings) {
    const PartHeader& part = plan.part();
    if (!plan.has_rgb && !plan.yc) {  // grey: Y in G
        const int width = img.width();
        parallel_for_rows(img.height(), width, [&](const RowChunk& c) {
            for (int y = c.y0; y < c.y1; ++y) {
                auto row = img.row(y);
                for (int x = 0; x < width; ++x) row[3 * x] = row[3 * x + 2] = row[3 * x + 1];
            }
        });
    }
    const Chromaticities chroma = part.has_chromaticities ? part.chromaticities : rec709_chromaticities;
    if (part.has_chromaticities && !options.keep_primaries && !is_rec709(chroma)) {
        if (const auto m = to_rec709(chroma)) {
            apply_matrix(img, *m);
        } else if (warnings) {
            warnings->push_back(quote_name(path) + ": the chromaticities do not define a colour space; the values are kept as they are");
        }
    }
}

FileInfo read_info(const ReadPlan& plan) {
    const PartHeader& part = plan.part();
    FileInfo info;
    info.format = "exr";
    info.fields = describe(plan.header);
    info.fields.emplace_back("part read", std::to_string(plan.part_index) + (part.name.empty() ? "" : " (" + part.name + ")"));
    info.fields.emplace_back("layer read", plan.layer.empty() ? "base" : plan.layer);
    info.fields.emplace_back("channels read", plan.yc ? "luminance/chroma (Y, RY, BY)" : plan.has_rgb ? "R, G, B" : "Y (grey)");
    return info;
}

}  // namespace hdrtone::io::exr

namespace hdrtone::io {

LoadedImage read_exr(std::span<const unsigned char> bytes, const std::string& path, const ReadOptions& options) {
    using namespace exr;
    const Input in(bytes, path, options);
    const ReadPlan plan = plan_read(in, in.size(), [&](std::uint64_t offset, std::size_t) { return in.data() + offset; });
    const PartHeader& part = plan.part();
    const Box& dw = part.data_window;
    const int width = plan.width, height = plan.height;
    const std::vector<Chunk>& chunks = plan.chunks;

    LoadedImage result;
    result.image = plan.every_value ? Image(width, height, Image::Uninitialized{}) : Image(width, height);
    Image& img = result.image;
    std::vector<std::optional<std::string>> errors(chunks.size());
    parallel_for(static_cast<int>(chunks.size()), [&](int i) {
        const Chunk& c = chunks[static_cast<std::size_t>(i)];
        errors[static_cast<std::size_t>(i)] = decode_chunk(plan, c, in.bytes().subspan(c.data, c.size), img.values().data(), 0);
    });
    for (std::size_t i = 0; i < chunks.size(); ++i)
        if (errors[i]) in.fail_binary(chunks[i].at, block_error(plan, i, *errors[i]));

    // Channels to RGB.
    if (plan.yc) {
        int xs = 1, ys = 1;
        for (std::size_t k = 0; k < part.channels.size(); ++k)
            if (plan.roles[k] == role_ry || plan.roles[k] == role_by) {
                xs = std::max(xs, part.channels[k].x_sampling);
                ys = std::max(ys, part.channels[k].y_sampling);
            }
        reconstruct_yc(img, xs, ys, part.has_chromaticities ? part.chromaticities : rec709_chromaticities);
    } else {
        // Subsampled R, G, B: each sample covers its x_sampling x y_sampling pixels.
        for (std::size_t k = 0; k < part.channels.size(); ++k) {
            const Channel& ch = part.channels[k];
            const Role r = plan.roles[k];
            if (r == role_none || (ch.x_sampling == 1 && ch.y_sampling == 1)) continue;
            const int slot = r == role_y ? 1 : r;
            for (int y = 0; y < height; ++y)
                for (int x = 0; x < width; ++x)
                    img.row(y)[3 * x + slot] = img.row(y - y % ch.y_sampling)[3 * (x - x % ch.x_sampling) + slot];
        }
    }
    finish_rows(img, plan, path, options, &result.warnings);

    // The display window.
    if (options.exr.display_window) {
        const Box& v = part.display_window;
        in.check_size(static_cast<std::uint64_t>(v.width()), static_cast<std::uint64_t>(v.height()), part.header_at, false);
        Image shown(static_cast<int>(v.width()), static_cast<int>(v.height()));
        const std::int64_t x0 = std::max(v.x_min, dw.x_min), x1 = std::min(v.x_max, dw.x_max);
        const std::int64_t y0 = std::max(v.y_min, dw.y_min), y1 = std::min(v.y_max, dw.y_max);
        for (std::int64_t y = y0; y <= y1 && x0 <= x1; ++y) {
            const float* src = img.row(static_cast<int>(y - dw.y_min)).data() + 3 * (x0 - dw.x_min);
            float* dst = shown.row(static_cast<int>(y - v.y_min)).data() + 3 * (x0 - v.x_min);
            std::memcpy(dst, src, static_cast<std::size_t>(x1 - x0 + 1) * 3 * sizeof(float));
        }
        img = std::move(shown);
    }
    result.info = read_info(plan);
    return result;
}

}  // namespace hdrtone::io
