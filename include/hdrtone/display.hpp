// SPDX-License-Identifier: MIT
#pragma once
// The last step of tone mapping: display-linear values (a tone mapper's result, linear light in
// [0, 1]) encoded with the display's transfer function, ready for an LDR file. A renderer's
// whole path is then typed:
//
//   hdrtone::Image ldr = hdrtone::to_display(hdrtone::tmo::reinhard02(std::move(frame), {}),
//                                            hdrtone::Encoding{});   // sRGB
//   hdrtone::write_image("frame.png", ldr, {.range = hdrtone::Range::ldr});
//
// write_image refuses to put display-linear values into an LDR file without this step (it would
// look dark): the image's kind says which step it is at.

#include <string_view>

#include "hdrtone/image.hpp"

namespace hdrtone {

// A display transfer function (--encode srgb|gamma:G|linear).
struct Encoding {
    enum class Kind { srgb, gamma, linear } kind = Kind::srgb;
    double gamma = 2.2;  // for Kind::gamma: v' = v^(1/gamma)
};

// Parses srgb, gamma:G (G > 0) or linear; throws UsageError naming what was expected.
Encoding parse_encoding(std::string_view text);

// Encodes every value with `encoding` (srgb and gamma clamp to [0, 1]; linear keeps the values,
// non-finite ones become 0) and marks the image display-encoded. Works in place.
Image to_display(Image image, const Encoding& encoding = {});

}  // namespace hdrtone
