// SPDX-License-Identifier: MIT
#pragma once
// Everything a renderer or tool needs: #include <hdrtone/hdrtone.hpp>

#include "hdrtone/color.hpp"
#include "hdrtone/tmo/color_params.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/image.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "hdrtone/registry.hpp"
#include "hdrtone/scene.hpp"
#include "hdrtone/stats.hpp"
#include "hdrtone/tmo/basic.hpp"
#include "hdrtone/tmo/display_curves.hpp"
#include "hdrtone/tmo/drago03.hpp"
#include "hdrtone/tmo/mantiuk08.hpp"
#include "hdrtone/tmo/reinhard02.hpp"
#include "hdrtone/tmo/reinhard05.hpp"
#include "hdrtone/version.hpp"
