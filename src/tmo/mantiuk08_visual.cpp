// SPDX-License-Identifier: MIT
// Mantiuk 2008, the visual model: the contrast transducer (paper eq. 6) and Daly's contrast
// sensitivity function (paper eq. 7, after S. Daly, "The Visible Differences Predictor", 1993).

#include <algorithm>
#include <cmath>

#include "tmo/mantiuk08_model.hpp"

namespace hdrtone::tmo::m08 {

double transducer(double contrast, double sensitivity) {
    // W: the log10 contrast G as a Weber fraction; S W is the contrast in threshold units.
    // T(G) = sign(G) * a ((1 + (S W)^3)^(1/3) - 1) / (k (b + S W)^e), the fit of the paper's
    // eq. 6 to the Mantiuk 2006 transducer, with a = 3.291, b = 3.433, e = 0.8, k = 0.2599.
    const double w = std::pow(10.0, std::abs(contrast)) - 1.0;
    const double sw = sensitivity * w;
    const double response =
        3.291 * (std::cbrt(1.0 + sw * sw * sw) - 1.0) / (0.2599 * std::pow(3.433 + sw, 0.8));
    return contrast < 0 ? -response : response;
}

double csf(double frequency, double adaptation_luminance) {
    if (!(frequency > 0)) return 0;  // no sensitivity to a uniform field
    // Daly's CSF for a 1 deg^2 image at 0.5 m, on the fovea (eccentricity 0), orientation 0:
    // S = P min(S1(rho), S1(rho / (r_a r_e r_theta))), with the peak calibration P = 250.
    constexpr double peak = 250;
    constexpr double eps = 0.9;
    constexpr double image_area = 1;  // deg^2
    constexpr double distance = 0.5;  // m
    const double l = adaptation_luminance;
    const double a = 0.801 * std::pow(1 + 0.7 / l, -0.2);
    const double b = 0.3 * std::pow(1 + 100 / l, 0.15);
    auto s1 = [&](double rho) {
        const double br = b * eps * rho;
        return std::pow(std::pow(3.23 * std::pow(rho * rho * image_area, -0.3), 5.0) + 1.0, -0.2) *
               a * eps * rho * std::exp(-br) * std::sqrt(1 + 0.06 * std::exp(br));
    };
    const double r_a = 0.856 * std::pow(distance, 0.14);  // accommodation
    const double r_e = 1.0;                               // eccentricity 0
    const double r_theta = 1.0;                           // (1 - 0.78)/2 cos(0) + (1 + 0.78)/2
    const double direct = s1(frequency);
    const double scaled = s1(frequency / (r_a * r_e * r_theta));
    return peak * std::min(direct, scaled);
}

}  // namespace hdrtone::tmo::m08
