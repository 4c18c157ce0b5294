// SPDX-License-Identifier: MIT
#pragma once
// Everything a renderer or tool needs: #include <hdrtone/hdrtone.hpp>

#include "hdrtone/color.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/image.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "hdrtone/registry.hpp"
#include "hdrtone/scene.hpp"
#include "hdrtone/stats.hpp"
#include "hdrtone/tmo/basic.hpp"
#include "hdrtone/version.hpp"
