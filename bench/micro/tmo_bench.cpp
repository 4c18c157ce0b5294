// SPDX-License-Identifier: MIT
// hdrtone_tmo_bench IMAGE [RUNS] [OPERATOR [--local]]: runs every operator of the registry (or
// one) on IMAGE in memory, with default parameters, through tone_map() as the CLI does (the
// --encode step included). Prints a Markdown row per operator: median ms and ns per pixel,
// twice: in place (tone_map(std::move(copy)) on a copy made untimed, whose pages are already
// touched: the operator's own cost, as in a renderer's loop that reuses its frame) and with a
// fresh copy (tone_map(image) of a const image: the copy into new memory is timed too, and on
// this VM first touch costs about 4 ms per MB).

#include <cstdio>
#include <string>

#include "bench_util.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "hdrtone/registry.hpp"

using namespace hdrtone;

namespace {

void run(const OperatorSpec& op, const Image& image, int runs, bool local) {
    ParamValues values = default_values(op);
    if (local) set_param(op, values, "local", "");
    Image work;
    const double in_place = bench::median_seconds(
        runs, [&] { work = image; }, [&] { work = tone_map(op, std::move(work), values); });
    const double fresh = bench::median_seconds(runs, [&] { (void)tone_map(op, image, values); });
    const double px = static_cast<double>(image.pixel_count());
    std::printf("| %s%s | %d | %.1f | %.2f | %.1f | %.2f |\n", std::string(op.name).c_str(),
                local ? " --local" : "", thread_limit(), in_place * 1e3, in_place * 1e9 / px, fresh * 1e3,
                fresh * 1e9 / px);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s IMAGE [RUNS] [OPERATOR [--local]]\n", argv[0]);
        return 2;
    }
    const int runs = argc > 2 ? std::stoi(argv[2]) : 5;
    try {
        const Image image = read_image(argv[1]).image;
        std::printf("| operator | threads | in place: median ms | ns per pixel | fresh copy: median ms | ns per pixel |\n"
                    "|---|---|---|---|---|---|\n");
        if (argc > 3) {
            const OperatorSpec* op = find_operator(argv[3]);
            if (!op) throw std::runtime_error(std::string("no operator ") + argv[3]);
            run(*op, image, runs, argc > 4 && std::string(argv[4]) == "--local");
            return 0;
        }
        for (const OperatorSpec* op : operators()) {
            run(*op, image, runs, false);
            if (op->name == "reinhard02") run(*op, image, runs, true);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
