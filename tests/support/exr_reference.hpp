// SPDX-License-Identifier: MIT
#pragma once
// Test helpers for the EXR block codecs: OpenEXR's view of a file through the test-only
// program tests/exr_chunks (raw chunks and OpenEXRCore's decompression of each), files made
// by OpenEXR's own tools and by OpenCV, and HALF words from real images.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hdrtone/io.hpp"
#include "io/exr_codec.hpp"
#include "support/test_support.hpp"

namespace hdrtone::test {

// Runs f, which must throw io::exr::CodecError with `needle` in its message.
template <class F>
void expect_codec_error(F f, const std::string& needle) {
    try {
        f();
        ADD_FAILURE() << "no CodecError (expected one mentioning \"" << needle << "\")";
    } catch (const io::exr::CodecError& e) {
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
}

// The helper's path, or "" when OpenEXR was not found at configure time.
inline std::string exr_chunks_tool() {
#ifdef HDRTONE_EXR_CHUNKS
    return HDRTONE_EXR_CHUNKS;
#else
    return "";
#endif
}

inline std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

inline int run_shell(const std::string& command) {
    const int status = std::system((command + " > /dev/null 2>&1").c_str());
    return status;
}

inline std::vector<unsigned char> load_bytes(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::vector<unsigned char>(std::istreambuf_iterator<char>(f), {});
}

struct RefChunk {
    io::exr::BlockShape shape;
    std::vector<unsigned char> packed, unpacked;
    std::size_t unpacked_size = 0;
};
struct RefFile {
    io::exr::Compression compression{};
    int storage = 0;
    std::vector<io::exr::Channel> channels;
    std::vector<RefChunk> chunks;
};

// Runs `exr_chunks dump` on `file` into `dir` and reads the result; fails the test (returns
// false) when the helper fails.
inline bool dump_reference(const std::filesystem::path& file, const std::filesystem::path& dir,
                           RefFile& out) {
    std::filesystem::create_directories(dir);
    const std::string cmd = shell_quote(exr_chunks_tool()) + " dump " + shell_quote(file.string()) +
                            " " + shell_quote(dir.string());
    if (run_shell(cmd) != 0) {
        ADD_FAILURE() << "exr_chunks dump failed: " << cmd;
        return false;
    }
    std::ifstream m(dir / "manifest.txt");
    std::string word;
    int comp = 0, count = 0;
    m >> word >> comp >> word >> out.storage >> word >> count;
    out.compression = static_cast<io::exr::Compression>(comp);
    for (int i = 0; i < count; ++i) {
        io::exr::Channel c;
        int type = 0, p_linear = 0;
        m >> c.name >> type >> c.x_sampling >> c.y_sampling >> p_linear;
        c.type = static_cast<io::exr::PixelType>(type);
        c.p_linear = p_linear != 0;
        out.channels.push_back(c);
    }
    m >> word >> count;
    for (int i = 0; i < count; ++i) {
        RefChunk c;
        std::size_t packed = 0;
        int lx, ly, tx, ty;
        m >> c.shape.x0 >> c.shape.y0 >> c.shape.width >> c.shape.height >> packed >>
            c.unpacked_size >> lx >> ly >> tx >> ty;
        c.packed = load_bytes(dir / (std::to_string(i) + ".packed"));
        c.unpacked = load_bytes(dir / (std::to_string(i) + ".unpacked"));
        if (c.packed.size() != packed || c.unpacked.size() != c.unpacked_size) {
            ADD_FAILURE() << "chunk " << i << " of " << file
                          << ": sizes disagree with the manifest";
            return false;
        }
        out.chunks.push_back(std::move(c));
    }
    if (!m) {
        ADD_FAILURE() << "unreadable manifest for " << file;
        return false;
    }
    return true;
}

// Fails the test when the OpenEXR helper was not built.
inline bool need_openexr() {
    if (exr_chunks_tool().empty()) {
        ADD_FAILURE() << "OpenEXR (libopenexr-dev) was not found at configure time: the OpenEXR "
                         "comparisons cannot run";
        return false;
    }
    return true;
}

// Decodes every compressed chunk of `ref` and compares with OpenEXR's bytes; returns the
// number of chunks compared.
inline std::size_t compare_chunks(const RefFile& ref, const std::string& what) {
    std::size_t compared = 0;
    for (std::size_t i = 0; i < ref.chunks.size(); ++i) {
        const auto& c = ref.chunks[i];
        if (c.packed.size() >= c.unpacked_size) continue;  // stored raw
        std::vector<unsigned char> out(c.unpacked_size, 0xcd);
        switch (ref.compression) {
            case io::exr::Compression::piz:
                io::exr::decompress_piz(c.packed, out, ref.channels, c.shape);
                break;
            case io::exr::Compression::pxr24:
                io::exr::decompress_pxr24(c.packed, out, ref.channels, c.shape);
                break;
            case io::exr::Compression::b44:
            case io::exr::Compression::b44a:
                io::exr::decompress_b44(c.packed, out, ref.channels, c.shape);
                break;
            default:
                ADD_FAILURE() << what << ": unexpected compression";
                return compared;
        }
        if (out != c.unpacked) {
            std::size_t k = 0;
            while (out[k] == c.unpacked[k]) ++k;
            ADD_FAILURE() << what << " chunk " << i << " (" << c.shape.x0 << "," << c.shape.y0
                          << " " << c.shape.width << "x" << c.shape.height
                          << "): first difference at byte " << k << ": ours " << int(out[k])
                          << ", OpenEXR " << int(c.unpacked[k]);
            return compared;
        }
        ++compared;
    }
    return compared;
}

// Whether OpenCV with OpenEXR support is available (python3-opencv).
inline bool have_opencv() {
    return run_shell("OPENCV_IO_ENABLE_OPENEXR=1 /usr/bin/python3 -c 'import cv2'") == 0;
}

// Writes `out` from the real image `hdr` with OpenCV: type 1 HALF, 2 FLOAT; compression as in
// the file (4 PIZ, 5 PXR24, 6 B44, 7 B44A). `crop` > 0 keeps a crop of that many columns and
// rows + 7 (odd sizes, so blocks are partial at the edges).
inline bool opencv_write_exr(const std::filesystem::path& hdr, const std::filesystem::path& out,
                             int type, int compression, int crop = 0) {
    std::ostringstream py;
    py << "import cv2\n"
       << "im = cv2.imread(" << shell_quote(hdr.string())
       << ", cv2.IMREAD_ANYDEPTH | cv2.IMREAD_COLOR)\n";
    if (crop > 0) py << "im = im[:" << crop + 7 << ", :" << crop << "].copy()\n";
    py << "im[0, 0] = (-1.5, 70000.0, 1e-7)\n"  // negative, beyond HALF_MAX, subnormal
       << "ok = cv2.imwrite(" << shell_quote(out.string()) << ", im, [cv2.IMWRITE_EXR_TYPE, "
       << type << ", cv2.IMWRITE_EXR_COMPRESSION, " << compression << "])\n"
       << "raise SystemExit(0 if ok else 1)\n";
    const std::filesystem::path script = out.string() + ".py";
    std::ofstream(script) << py.str();
    return run_shell("OPENCV_IO_ENABLE_OPENEXR=1 /usr/bin/python3 " +
                     shell_quote(script.string())) == 0;
}

// IEEE binary16 bits of f, round to nearest even (straightforward: scale and round).
inline std::uint16_t half_bits(float f) {
    const std::uint16_t sign = std::signbit(f) ? 0x8000 : 0;
    const double a = std::fabs(static_cast<double>(f));
    if (std::isnan(f)) return sign | 0x7e00;
    if (a >= 65520.0) return sign | 0x7c00;
    if (a < std::ldexp(1.0, -14)) {
        return static_cast<std::uint16_t>(
            sign | static_cast<int>(std::nearbyint(a * std::ldexp(1.0, 24))));
    }
    int e = 0;
    std::frexp(a, &e);                                       // a = m 2^e, m in [0.5, 1)
    const double m = std::nearbyint(std::ldexp(a, 11 - e));  // 11 bits: 1024..2048
    int exponent = e - 1 + 15;
    int mantissa = static_cast<int>(m) - 1024;
    if (mantissa == 1024) {
        mantissa = 0;
        ++exponent;
    }
    return static_cast<std::uint16_t>(sign | exponent << 10 | mantissa);
}

// HALF bits of the R, G, B values of a real image, row by row.
inline std::vector<std::uint16_t> real_half_words(const std::string& relative) {
    const Image image = hdrtone::read_image(data_file(relative)).image;
    std::vector<std::uint16_t> words;
    words.reserve(image.pixel_count() * 3);
    for (int y = 0; y < image.height(); ++y) {
        for (float v : image.row(y)) words.push_back(half_bits(v));
    }
    return words;
}

}  // namespace hdrtone::test
