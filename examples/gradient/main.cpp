// SPDX-License-Identifier: MIT
// gradient OUT.ppm: "renders" a horizontal HDR gradient from 0 to 100 and saves it with hdrtone,
// then tone-maps it for a screen into OUT.ppm.png.
#include <hdrtone/hdrtone.hpp>

#include <iostream>
#include <string>
#include <utility>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: gradient OUT.ppm\n";
        return 2;
    }
    hdrtone::Image image(256, 64);
    for (int y = 0; y < image.height(); ++y) {
        auto row = image.row(y);
        for (int x = 0; x < image.width(); ++x) {
            const float radiance = 100.0f * static_cast<float>(x) / (image.width() - 1);
            row[3 * x + 0] = radiance;
            row[3 * x + 1] = 0.5f * radiance;
            row[3 * x + 2] = 0.25f * radiance;
        }
    }
    try {
        hdrtone::write_image(argv[1], image);  // the assignment's HDR PPM: #MAX=100, c = 2^30
        hdrtone::Image back = hdrtone::read_image(argv[1]).image;
        std::cout << "wrote " << argv[1] << ": " << back.width() << "x" << back.height()
                  << ", max " << hdrtone::max_value(back) << "\n";
        // For a screen: tone-map (display-linear values), then encode for the display (sRGB);
        // write_image refuses an LDR file of display-linear values, which would look dark.
        const hdrtone::Image ldr =
            hdrtone::to_display(hdrtone::tmo::reinhard02(std::move(back), {}), hdrtone::Encoding{});
        const std::string png = std::string(argv[1]) + ".png";
        hdrtone::write_image(png, ldr, {.range = hdrtone::Range::ldr});
        std::cout << "wrote " << png << "\n";
    } catch (const hdrtone::Error& e) {
        std::cerr << "gradient: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
