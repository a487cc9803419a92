// vkspline::core: the whole CPU side of the API (no Vulkan): bases, splines, the double
// reference, adaptive subdivision, NURBS, track files, the ride. Link vkspline::core.
#pragma once

#include "vkspline/core/arc_length.hpp"
#include "vkspline/core/basis.hpp"
#include "vkspline/core/catmull_rom_param.hpp"
#include "vkspline/core/continuity.hpp"
#include "vkspline/core/conversion.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/core/fast_eval.hpp"
#include "vkspline/core/lagrange.hpp"
#include "vkspline/core/local_origin.hpp"
#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/rational_subdivision.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/core/repeated_points.hpp"
#include "vkspline/core/ride.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/core/subdivision.hpp"
#include "vkspline/core/track.hpp"
#include "vkspline/core/track_schema.hpp"
#include "vkspline/core/vec.hpp"
#include "vkspline/version.hpp"
