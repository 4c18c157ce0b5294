// SPDX-License-Identifier: MIT
// exr_reference decode IN.exr OUT.pfm [--part N] [--layer NAME] [--rgba]
//     OpenEXR's own decode of the data window: Imf::InputPart with a FLOAT frame buffer for
//     R, G, B (missing channels 0; a file with Y and no R, G, B reads Y into all three), or
//     with --rgba Imf::RgbaInputFile (luminance/chroma files). Written as a little-endian PFM.
// exr_reference make KIND OUT.exr [COMPRESSION]
//     KIND: yc-edges (luminance/chroma with saturated sharp edges), layered (pbrt-style Albedo.R... plus a base layer), blender (ViewLayer.Combined.*
//     only), yc (RgbaOutputFile WRITE_YC, chroma subsampled), window (data window offset
//     inside a larger display window), decreasing (DECREASING_Y line order), uint (R,G,B UINT),
//     float (R,G,B FLOAT), depth (Z only), chroma (non-Rec.709 chromaticities, XYZ-like, white E).
//     COMPRESSION: none rle zips zip piz pxr24 b44 b44a (default zip).
#include <ImfChannelList.h>
#include <ImfChromaticities.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputPart.h>
#include <ImfMultiPartInputFile.h>
#include <ImfOutputFile.h>
#include <ImfRgbaFile.h>
#include <ImfStandardAttributes.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

bool write_pfm(const char* path, int w, int h, const std::vector<float>& rgb) {
    std::FILE* f = std::fopen(path, "wb");
    if (!f) return false;
    std::fprintf(f, "PF\n%d %d\n-1\n", w, h);
    for (int y = h - 1; y >= 0; --y) std::fwrite(rgb.data() + 3 * static_cast<size_t>(y) * w, 4, 3 * static_cast<size_t>(w), f);
    return std::fclose(f) == 0;
}

int decode(int argc, char** argv) {
    const char* in = argv[2];
    const char* out = argv[3];
    int part = 0;
    std::string layer;
    bool rgba = false;
    for (int i = 4; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--part" && i + 1 < argc) part = std::atoi(argv[++i]);
        else if (a == "--layer" && i + 1 < argc) layer = argv[++i];
        else if (a == "--rgba") rgba = true;
    }
    if (rgba) {
        Imf::RgbaInputFile file(in);
        const Imath::Box2i dw = file.dataWindow();
        const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
        std::vector<Imf::Rgba> px(static_cast<size_t>(w) * h);
        file.setFrameBuffer(px.data() - dw.min.x - static_cast<size_t>(dw.min.y) * w, 1, w);
        file.readPixels(dw.min.y, dw.max.y);
        std::vector<float> rgb(3 * px.size());
        for (size_t i = 0; i < px.size(); ++i) {
            rgb[3 * i] = px[i].r;
            rgb[3 * i + 1] = px[i].g;
            rgb[3 * i + 2] = px[i].b;
        }
        return write_pfm(out, w, h, rgb) ? 0 : 1;
    }
    Imf::MultiPartInputFile file(in);
    Imf::InputPart input(file, part);
    const Imf::Header& header = input.header();
    const Imath::Box2i dw = header.dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    std::vector<float> rgb(3 * static_cast<size_t>(w) * h, 0.0f);
    const std::string prefix = layer.empty() ? "" : layer + ".";
    bool has_rgb = false;
    for (const char* c : {"R", "G", "B"}) has_rgb |= header.channels().findChannel(prefix + c) != nullptr;
    Imf::FrameBuffer fb;
    char* base = reinterpret_cast<char*>(rgb.data() - 3 * (dw.min.x + static_cast<ptrdiff_t>(dw.min.y) * w));
    const size_t xs = 3 * sizeof(float), ys = xs * w;
    if (has_rgb) {
        const char* names[3] = {"R", "G", "B"};
        for (int k = 0; k < 3; ++k) fb.insert(prefix + names[k], Imf::Slice(Imf::FLOAT, base + 4 * k, xs, ys, 1, 1, 0.0));
    } else {
        fb.insert(prefix + "Y", Imf::Slice(Imf::FLOAT, base + 4, xs, ys, 1, 1, 0.0));
    }
    input.setFrameBuffer(fb);
    input.readPixels(dw.min.y, dw.max.y);
    if (!has_rgb)
        for (size_t i = 0; i < rgb.size(); i += 3) rgb[i] = rgb[i + 2] = rgb[i + 1];
    return write_pfm(out, w, h, rgb) ? 0 : 1;
}

Imf::Compression compression_of(const std::string& s) {
    const char* names[] = {"none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a"};
    for (int i = 0; i < 8; ++i)
        if (s == names[i]) return static_cast<Imf::Compression>(i);
    return Imf::ZIP_COMPRESSION;
}

// A smooth test pattern with colour, negatives and a few large values.
float pattern(int x, int y, int k) {
    const float v = 0.5f + 0.45f * std::sin(0.07f * x + 1.3f * k) * std::cos(0.05f * y - 0.7f * k);
    if ((x * 7 + y * 3 + k) % 97 == 0) return v * 300.0f;
    return v * (k + 1);
}

int make(int argc, char** argv) {
    const std::string kind = argv[2];
    const char* out = argv[3];
    const Imf::Compression comp = compression_of(argc > 4 ? argv[4] : "zip");
    if (kind == "yc" || kind == "yc-edges") {
        const int w = 68, h = 46;  // chroma is sampled 2 x 2: even sizes
        Imf::RgbaOutputFile file(out, w, h, Imf::WRITE_YC, 1.0f, Imath::V2f(0, 0), 1.0f, Imf::INCREASING_Y, comp);
        std::vector<Imf::Rgba> px(static_cast<size_t>(w) * h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                Imf::Rgba& p = px[static_cast<size_t>(y) * w + x];
                // yc: smooth and positive. yc-edges: saturated blocks with sharp edges, where the
                // chroma filter rings and the library's saturation clamp acts.
                p.r = 0.6f + 0.3f * std::sin(0.11f * x) * std::cos(0.07f * y);
                p.g = 0.5f + 0.2f * std::cos(0.05f * x + 0.09f * y);
                p.b = 0.4f + 0.3f * std::sin(0.06f * y + 1.0f);
                if (kind == "yc-edges" && ((x / 9 + y / 7) % 3 == 0)) {
                    p.r = 4.0f;
                    p.g = 0.05f;
                    p.b = 0.01f * (x % 5);
                }
                p.a = 1;
            }
        file.setFrameBuffer(px.data(), 1, w);
        file.writePixels(h);
        return 0;
    }
    const int w = 67, h = 45;
    Imath::Box2i data(Imath::V2i(0, 0), Imath::V2i(w - 1, h - 1));
    Imath::Box2i display = data;
    if (kind == "window") {
        data = Imath::Box2i(Imath::V2i(-5, 7), Imath::V2i(-5 + w - 1, 7 + h - 1));
        display = Imath::Box2i(Imath::V2i(-10, 0), Imath::V2i(80, 60));
    }
    Imf::Header header(display, data, 1.0f, Imath::V2f(0, 0), 1.0f,
                       kind == "decreasing" ? Imf::DECREASING_Y : Imf::INCREASING_Y, comp);
    Imf::PixelType type = kind == "uint" ? Imf::UINT : kind == "float" || kind == "chroma" ? Imf::FLOAT : Imf::HALF;
    std::vector<std::string> names;
    if (kind == "layered") names = {"Albedo.B", "Albedo.G", "Albedo.R", "B", "G", "R", "Z"};
    else if (kind == "depth") names = {"Z"};
    else if (kind == "blender") names = {"ViewLayer.Combined.A", "ViewLayer.Combined.B", "ViewLayer.Combined.G", "ViewLayer.Combined.R", "ViewLayer.Depth.Z"};
    else names = {"A", "B", "G", "R"};
    for (const auto& n : names) header.channels().insert(n, Imf::Channel(type));
    if (kind == "chroma") {
        Imf::addChromaticities(header, Imf::Chromaticities(Imath::V2f(0.7347f, 0.2653f), Imath::V2f(0.0f, 1.0f),
                                                           Imath::V2f(0.0001f, -0.077f), Imath::V2f(1.0f / 3, 1.0f / 3)));
    }
    Imf::OutputFile file(out, header);
    const size_t n = static_cast<size_t>(w) * h;
    std::vector<std::vector<float>> planes(names.size(), std::vector<float>(n));
    std::vector<std::vector<uint32_t>> uplanes(names.size(), std::vector<uint32_t>(n));
    std::vector<std::vector<half>> hplanes(names.size(), std::vector<half>(n));
    Imf::FrameBuffer fb;
    for (size_t c = 0; c < names.size(); ++c) {
        const char last = names[c].back();
        const int k = last == 'R' ? 0 : last == 'G' ? 1 : last == 'B' ? 2 : 3;
        const float layer_scale = names[c].find('.') != std::string::npos ? 0.5f : 1.0f;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const size_t i = static_cast<size_t>(y) * w + x;
                planes[c][i] = pattern(x, y, k) * layer_scale;
                uplanes[c][i] = static_cast<uint32_t>(x * 1000 + y * 7 + k);
                hplanes[c][i] = half(planes[c][i]);
            }
        // OutputFile does not convert: the frame buffer has the channel's type.
        const size_t size = type == Imf::HALF ? 2 : 4;
        char* base = type == Imf::UINT ? reinterpret_cast<char*>(uplanes[c].data())
                     : type == Imf::HALF ? reinterpret_cast<char*>(hplanes[c].data())
                                         : reinterpret_cast<char*>(planes[c].data());
        base -= size * (data.min.x + static_cast<ptrdiff_t>(data.min.y) * w);
        fb.insert(names[c], Imf::Slice(type, base, size, size * static_cast<size_t>(w)));
    }
    file.setFrameBuffer(fb);
    file.writePixels(h);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        if (argc >= 4 && std::strcmp(argv[1], "decode") == 0) return decode(argc, argv);
        if (argc >= 4 && std::strcmp(argv[1], "make") == 0) return make(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "exr_reference: %s\n", e.what());
        return 1;
    }
    std::fprintf(stderr, "usage: exr_reference decode IN.exr OUT.pfm [--part N] [--layer L] [--rgba]\n"
                         "       exr_reference make KIND OUT.exr [COMPRESSION]\n");
    return 2;
}
