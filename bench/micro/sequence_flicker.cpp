// SPDX-License-Identifier: MIT
// The flicker measurement of issue 16 (bench/sequence_flicker.sh runs it):
//   hdrtone_sequence_flicker make IMAGE DIR [FRAMES] [STEP] [GAIN]
//     writes DIR/frame_NNN.pfm: IMAGE, with its top fifth multiplied by GAIN (50) from frame
//     STEP (30) on, FRAMES (60) frames;
//   hdrtone_sequence_flicker run DIR OPERATOR [FPS] [ADAPT_SECONDS]
//     tone-maps the frames frame by frame (tone_map) and as a sequence (SequenceToneMapper),
//     and prints per frame the mean 8-bit code value of the lower four fifths and its change.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/registry.hpp"
#include "hdrtone/sequence.hpp"

using namespace hdrtone;

namespace {

double lower_mean(const Image& img) {
    double sum = 0;
    std::size_t n = 0;
    for (int y = img.height() / 5; y < img.height(); ++y)
        for (float v : img.row(y)) {
            sum += std::round(std::clamp(v, 0.0f, 1.0f) * 255.0f);
            ++n;
        }
    return n ? sum / static_cast<double>(n) : 0.0;
}

std::filesystem::path frame_path(const std::filesystem::path& dir, int k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.pfm", k);
    return dir / name;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const std::string mode = argc > 1 ? argv[1] : "";
        if (mode == "make" && argc >= 4) {
            const Image base = read_image(argv[2]).image;
            const std::filesystem::path dir = argv[3];
            const int frames = argc > 4 ? std::stoi(argv[4]) : 60;
            const int step = argc > 5 ? std::stoi(argv[5]) : 30;
            const float gain = argc > 6 ? std::stof(argv[6]) : 50.0f;
            std::filesystem::create_directories(dir);
            Image lit = base;
            for (int y = 0; y < lit.height() / 5; ++y)
                for (float& v : lit.row(y)) v *= gain;
            for (int k = 0; k < frames; ++k) write_image(frame_path(dir, k), k < step ? base : lit);
            return 0;
        }
        if (mode == "run" && argc >= 4) {
            const std::filesystem::path dir = argv[2];
            const OperatorSpec* op = find_operator(argv[3]);
            if (!op) throw UsageError(std::string("no operator ") + argv[3]);
            const SequenceParams sp{.fps = argc > 4 ? std::stod(argv[4]) : 25.0,
                                    .adapt_seconds = argc > 5 ? std::stod(argv[5]) : 0.5};
            const ParamValues values = default_values(*op);
            SequenceToneMapper seq(*op, values, sp);
            std::printf("frame  frame-by-frame  change  sequence  change\n");
            double prev_f = 0, prev_s = 0, max_f = 0, max_s = 0;
            for (int k = 0; std::filesystem::exists(frame_path(dir, k)); ++k) {
                const Image frame = read_image(frame_path(dir, k)).image;
                const double f = lower_mean(tone_map(*op, frame, values));
                const double s = lower_mean(seq.next(frame));
                const double df = k ? f - prev_f : 0, ds = k ? s - prev_s : 0;
                max_f = std::max(max_f, std::abs(df));
                max_s = std::max(max_s, std::abs(ds));
                std::printf("%5d  %14.2f  %6.2f  %8.2f  %6.2f\n", k, f, df, s, ds);
                prev_f = f;
                prev_s = s;
            }
            std::printf("largest change: frame by frame %.2f, sequence %.2f (%.1f %% of it; fps %g, adapt %g s, alpha %.4f)\n",
                        max_f, max_s, max_f > 0 ? 100 * max_s / max_f : 0.0, sp.fps, sp.adapt_seconds, seq.alpha());
            return 0;
        }
        std::fprintf(stderr, "usage: %s make IMAGE DIR [FRAMES] [STEP] [GAIN] | run DIR OPERATOR [FPS] [ADAPT_SECONDS]\n", argv[0]);
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hdrtone_sequence_flicker: %s\n", e.what());
        return 1;
    }
}
