// SPDX-License-Identifier: MIT
// Test-only helper linked to Debian's OpenEXR (not part of hdrtone): gives the codec tests
// OpenEXR's view of real files.
//
//   exr_chunks dump IN.exr DIR     DIR/manifest.txt, and per chunk i DIR/i.packed (the block as
//                                  stored) and DIR/i.unpacked (OpenEXRCore's decompression)
//   exr_chunks write IN.exr DIR OUT.exr
//                                  OUT = IN's header with PIZ compression and the chunks
//                                  DIR/i.piz (in dump's order); a chunk not smaller than the
//                                  raw block is stored raw from DIR/i.unpacked, as OpenEXR does
//   exr_chunks write IN.exr DIR OUT.exr COMPRESSION EXT
//                                  the same with another compression number and DIR/i.EXT
//   exr_chunks plinear OUT.exr COMPRESSION [single]
//                                  a 38x46 (B44) or 398x46 file (Imf::OutputFile) with a pLinear
//                                  HALF channel "Y", a FLOAT "Z", a HALF "a", a 2x2-sampled HALF
//                                  "c" and a UINT "n", of varied values; "single": 1024x1024,
//                                  "Y" only
//   exr_chunks pixels IN.exr OUT.bin
//                                  every channel of level 0 read with Imf::InputFile (the C++
//                                  library's own decoders), native types, channel after channel
//
// manifest.txt: "compression C", "storage S" (0 scanline, 1 tiled), "channels K" and K lines
// "name type x_sampling y_sampling p_linear", "chunks M" and M lines
// "x0 y0 width height packed_size unpacked_size level_x level_y tile_x tile_y".

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <openexr.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

void check(exr_result_t r, const char* what) {
    if (r != EXR_ERR_SUCCESS) {
        std::cerr << "exr_chunks: " << what << ": " << exr_get_default_error_message(r) << "\n";
        std::exit(1);
    }
}

void write_file(const std::string& path, const void* data, std::size_t n) {
    std::ofstream f(path, std::ios::binary);
    f.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
    if (!f) {
        std::cerr << "exr_chunks: cannot write " << path << "\n";
        std::exit(1);
    }
}

std::vector<char> read_file(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) {
        std::cerr << "exr_chunks: cannot read " << path << "\n";
        std::exit(1);
    }
    return std::vector<char>(std::istreambuf_iterator<char>(f), {});
}

struct ChunkRef {
    exr_chunk_info_t info;
    int level_x, level_y, tile_x, tile_y;
};

std::vector<ChunkRef> chunk_list(exr_context_t ctxt) {
    exr_storage_t storage;
    check(exr_get_storage(ctxt, 0, &storage), "storage");
    std::vector<ChunkRef> list;
    if (storage == EXR_STORAGE_SCANLINE) {
        exr_attr_box2i_t dw;
        int32_t lines;
        check(exr_get_data_window(ctxt, 0, &dw), "data window");
        check(exr_get_scanlines_per_chunk(ctxt, 0, &lines), "lines per chunk");
        for (int y = dw.min.y; y <= dw.max.y; y += lines) {
            ChunkRef c{};
            check(exr_read_scanline_chunk_info(ctxt, 0, y, &c.info), "scanline chunk info");
            list.push_back(c);
        }
    } else if (storage == EXR_STORAGE_TILED) {
        int32_t nlx, nly;
        uint32_t tw, th;
        exr_tile_level_mode_t mode;
        exr_tile_round_mode_t round;
        check(exr_get_tile_levels(ctxt, 0, &nlx, &nly), "tile levels");
        check(exr_get_tile_descriptor(ctxt, 0, &tw, &th, &mode, &round), "tile descriptor");
        for (int ly = 0; ly < nly; ++ly) {
            for (int lx = 0; lx < nlx; ++lx) {
                if (mode == EXR_TILE_MIPMAP_LEVELS && lx != ly) continue;
                int32_t lw, lh;
                check(exr_get_level_sizes(ctxt, 0, lx, ly, &lw, &lh), "level sizes");
                for (int ty = 0; ty * static_cast<int>(th) < lh; ++ty) {
                    for (int tx = 0; tx * static_cast<int>(tw) < lw; ++tx) {
                        ChunkRef c{};
                        check(exr_read_tile_chunk_info(ctxt, 0, tx, ty, lx, ly, &c.info),
                              "tile info");
                        c.level_x = lx;
                        c.level_y = ly;
                        c.tile_x = tx;
                        c.tile_y = ty;
                        list.push_back(c);
                    }
                }
            }
        }
    } else {
        std::cerr << "exr_chunks: deep parts are not supported\n";
        std::exit(1);
    }
    return list;
}

int dump(const std::string& in, const std::string& dir) {
    exr_context_t ctxt;
    check(exr_start_read(&ctxt, in.c_str(), nullptr), "open");
    exr_compression_t comp;
    exr_storage_t storage;
    const exr_attr_chlist_t* chlist;
    exr_attr_box2i_t dw;
    uint32_t tw = 0, th = 0;
    check(exr_get_compression(ctxt, 0, &comp), "compression");
    check(exr_get_storage(ctxt, 0, &storage), "storage");
    check(exr_get_channels(ctxt, 0, &chlist), "channels");
    check(exr_get_data_window(ctxt, 0, &dw), "data window");
    if (storage == EXR_STORAGE_TILED) {
        exr_tile_level_mode_t mode;
        exr_tile_round_mode_t round;
        check(exr_get_tile_descriptor(ctxt, 0, &tw, &th, &mode, &round), "tile descriptor");
    }
    std::ostringstream m;
    m << "compression " << static_cast<int>(comp) << "\nstorage " << static_cast<int>(storage)
      << "\nchannels " << chlist->num_channels << "\n";
    for (int i = 0; i < chlist->num_channels; ++i) {
        const exr_attr_chlist_entry_t& e = chlist->entries[i];
        m << e.name.str << " " << static_cast<int>(e.pixel_type) << " " << e.x_sampling << " "
          << e.y_sampling << " " << static_cast<int>(e.p_linear) << "\n";
    }
    std::vector<ChunkRef> chunks = chunk_list(ctxt);
    m << "chunks " << chunks.size() << "\n";
    for (std::size_t i = 0; i < chunks.size(); ++i) {
        ChunkRef& c = chunks[i];
        int x0 = dw.min.x, y0 = c.info.start_y;
        if (storage == EXR_STORAGE_TILED) {
            x0 = dw.min.x + c.tile_x * static_cast<int>(tw);
            y0 = dw.min.y + c.tile_y * static_cast<int>(th);
        }
        std::vector<unsigned char> packed(c.info.packed_size);
        check(exr_read_chunk(ctxt, 0, &c.info, packed.data()), "read chunk");
        write_file(dir + "/" + std::to_string(i) + ".packed", packed.data(), packed.size());
        if (c.info.packed_size == c.info.unpacked_size) {
            // Stored raw (OpenEXR stores a block raw when compression does not shrink it);
            // OpenEXRCore 3.1 tries to B44-decode such tiny tiles and fails.
            write_file(dir + "/" + std::to_string(i) + ".unpacked", packed.data(), packed.size());
        } else {
            exr_decode_pipeline_t decode = EXR_DECODE_PIPELINE_INITIALIZER;
            check(exr_decoding_initialize(ctxt, 0, &c.info, &decode), "decoding init");
            // No channel outputs: only the read and decompress steps run.
            check(exr_decoding_choose_default_routines(ctxt, 0, &decode), "decoding routines");
            check(exr_decoding_run(ctxt, 0, &decode), "decoding run");
            write_file(dir + "/" + std::to_string(i) + ".unpacked", decode.unpacked_buffer,
                       c.info.unpacked_size);
            exr_decoding_destroy(ctxt, &decode);
        }
        m << x0 << " " << y0 << " " << c.info.width << " " << c.info.height << " "
          << c.info.packed_size << " " << c.info.unpacked_size << " " << c.level_x << " "
          << c.level_y << " " << c.tile_x << " " << c.tile_y << "\n";
    }
    exr_finish(&ctxt);
    const std::string text = m.str();
    write_file(dir + "/manifest.txt", text.data(), text.size());
    return 0;
}

int write(const std::string& in, const std::string& dir, const std::string& out,
          int compression = EXR_COMPRESSION_PIZ, const std::string& ext = "piz") {
    exr_context_t src;
    check(exr_start_read(&src, in.c_str(), nullptr), "open");
    exr_storage_t storage;
    check(exr_get_storage(src, 0, &storage), "storage");
    std::vector<ChunkRef> chunks = chunk_list(src);
    exr_context_t dst;
    check(exr_start_write(&dst, out.c_str(), EXR_WRITE_FILE_DIRECTLY, nullptr), "create");
    int part;
    check(exr_add_part(dst, "", storage, &part), "add part");
    check(exr_copy_unset_attributes(dst, part, src, 0), "copy header");
    check(exr_set_compression(dst, part, static_cast<exr_compression_t>(compression)),
          "set compression");
    check(exr_write_header(dst), "write header");
    for (std::size_t i = 0; i < chunks.size(); ++i) {
        const ChunkRef& c = chunks[i];
        std::vector<char> data = read_file(dir + "/" + std::to_string(i) + "." + ext);
        if (data.size() >= c.info.unpacked_size)
            data = read_file(dir + "/" + std::to_string(i) + ".unpacked");
        if (storage == EXR_STORAGE_SCANLINE) {
            check(exr_write_scanline_chunk(dst, part, c.info.start_y, data.data(), data.size()),
                  "write chunk");
        } else {
            check(exr_write_tile_chunk(dst, part, c.tile_x, c.tile_y, c.level_x, c.level_y,
                                       data.data(), data.size()),
                  "write tile");
        }
    }
    check(exr_finish(&dst), "finish");
    exr_finish(&src);
    return 0;
}

int plinear(const std::string& out, int compression, bool single) {
    // Wider for the lossless codecs, so that blocks are big enough for PIZ to pay.
    const int width = single ? 1024 : compression >= 6 ? 38 : 398, height = single ? 1024 : 46;
    Imf::Header header(width, height);
    header.compression() = static_cast<Imf::Compression>(compression);
    header.channels().insert("Y", Imf::Channel(Imf::HALF, 1, 1, true));
    if (!single) {
        header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
        header.channels().insert("a", Imf::Channel(Imf::HALF));
        header.channels().insert("c", Imf::Channel(Imf::HALF, 2, 2));
        header.channels().insert("n", Imf::Channel(Imf::UINT));
    }
    std::vector<half> y(static_cast<std::size_t>(width) * height), a(y.size()), c(y.size());
    std::vector<float> z(y.size());
    std::vector<unsigned> u(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) {
        const int px = static_cast<int>(i % width), py = static_cast<int>(i / width);
        // Smooth areas (flat blocks for B44A), ramps over many magnitudes, and every pattern
        // of bits now and then.
        float v = py < 8 ? 2.0f : std::exp2(static_cast<float>(px - 18) * 0.7f + py * 0.05f);
        if ((px * 7 + py * 13) % 11 == 0) v = -v;
        y[i] = v;
        half h;
        // Any bits for B44 (NaN, infinities...); for the lossless codecs, few enough distinct
        // values that compression pays (else OpenEXR stores the block raw).
        const unsigned bits = i * 40503u;
        h.setBits(static_cast<unsigned short>(compression >= 6 ? bits : 0x3000u + bits % 600u));
        a[i] = (px / 4 + py / 4) % 3 == 0 ? h : half(static_cast<float>(px - py));
        c[i] = half(static_cast<float>(px * py) * 0.01f);
        z[i] = static_cast<float>(i) * 1.5f - 100.0f;
        u[i] = px % 5 == 0 ? 4000000000u - static_cast<unsigned>(i) : static_cast<unsigned>(py * 3);
    }
    Imf::FrameBuffer fb;
    fb.insert("Y", Imf::Slice(Imf::HALF, reinterpret_cast<char*>(y.data()), 2, 2 * width));
    if (!single) {
        fb.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(z.data()), 4, 4 * width));
        fb.insert("a", Imf::Slice(Imf::HALF, reinterpret_cast<char*>(a.data()), 2, 2 * width));
        fb.insert("n", Imf::Slice(Imf::UINT, reinterpret_cast<char*>(u.data()), 4, 4 * width));
        // Sampled channels are addressed as (x / 2, y / 2) of a half-size buffer.
        fb.insert("c", Imf::Slice(Imf::HALF, reinterpret_cast<char*>(c.data()), 2, 2 * (width / 2),
                                  2, 2));
    }
    Imf::OutputFile file(out.c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(height);
    return 0;
}

int pixels(const std::string& in, const std::string& out) {
    Imf::InputFile file(in.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    const long width = dw.max.x - dw.min.x + 1, height = dw.max.y - dw.min.y + 1;
    std::vector<std::vector<char>> buffers;
    Imf::FrameBuffer fb;
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it) {
        const Imf::Channel& ch = it.channel();
        const std::size_t size = ch.type == Imf::HALF ? 2 : 4;
        const long w = width / ch.xSampling + 1, h = height / ch.ySampling + 1;
        buffers.emplace_back(static_cast<std::size_t>(w * h) * size, 0);
        char* base = buffers.back().data() - (static_cast<long>(dw.min.x / ch.xSampling) +
                                              static_cast<long>(dw.min.y / ch.ySampling) * w) *
                                                 static_cast<long>(size);
        fb.insert(it.name(), Imf::Slice(ch.type, base, size, size * w, ch.xSampling, ch.ySampling));
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    std::ofstream f(out, std::ios::binary);
    for (const auto& b : buffers) f.write(b.data(), static_cast<std::streamsize>(b.size()));
    return f ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::string> a(argv + 1, argv + argc);
    try {
        if (a.size() == 3 && a[0] == "dump") return dump(a[1], a[2]);
        if (a.size() == 4 && a[0] == "write") return write(a[1], a[2], a[3]);
        if (a.size() == 6 && a[0] == "write") return write(a[1], a[2], a[3], std::stoi(a[4]), a[5]);
        if ((a.size() == 3 || a.size() == 4) && a[0] == "plinear")
            return plinear(a[1], std::stoi(a[2]), a.size() == 4);
        if (a.size() == 3 && a[0] == "pixels") return pixels(a[1], a[2]);
    } catch (const std::exception& e) {
        std::cerr << "exr_chunks: " << e.what() << "\n";
        return 1;
    }
    std::cerr << "usage: exr_chunks dump IN DIR | write IN DIR OUT | pixels IN OUT\n";
    return 2;
}
