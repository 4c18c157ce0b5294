// SPDX-License-Identifier: MIT
#pragma once
// A procedural HDR test scene, the bundled sample: a room with a window. Through the window a
// sky and a sun about 10^4 times brighter than the dark interior, which is lit by a lamp;
// dark window mullions in front of the bright sky make halos easy to see. Deterministic.

#include "hdrtone/image.hpp"

namespace hdrtone {

Image make_sample_scene(int width = 640, int height = 400);

}  // namespace hdrtone
