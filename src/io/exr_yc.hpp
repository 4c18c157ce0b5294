// SPDX-License-Identifier: MIT
#pragma once
// Luminance/chroma OpenEXR images (channels Y, RY, BY, the chroma usually sampled 2 x 2), turned
// into RGB the way OpenEXR's RgbaInputFile does ("Technical Introduction to OpenEXR", section
// on luminance/chroma images): the missing chroma samples are interpolated with the library's
// 27-tap reconstruction filter, horizontally then vertically, and
//   R = (RY + 1) Y, B = (BY + 1) Y, G = (Y - R yw_r - B yw_b) / yw_g
// with the luminance weights yw of the file's chromaticities (row Y of RGB -> XYZ, normalised),
// then the library's clamp of pixels far more saturated than their neighbours. Computed in
// float where the library rounds every step to half.

#include "core/primaries.hpp"
#include "hdrtone/image.hpp"

namespace hdrtone::io::exr {

// `image` holds Y in G at every pixel, RY in R and BY in B at the pixels whose data-window
// coordinates are multiples of the chroma sampling (the data window origin is a multiple of it).
void reconstruct_yc(Image& image, int x_sampling, int y_sampling, const Chromaticities& chromaticities);

}  // namespace hdrtone::io::exr
