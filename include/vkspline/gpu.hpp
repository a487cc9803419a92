// vkspline::gpu: the Vulkan backend (contexts, resident curves, the evaluation, subdivision
// and tessellation passes). Link vkspline::gpu; it brings vkspline::core.
#pragma once

#include "vkspline/core.hpp"
#include "vkspline/gpu/arc_length.hpp"
#include "vkspline/gpu/buffer.hpp"
#include "vkspline/gpu/closest_points.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/curve_bounds.hpp"
#include "vkspline/gpu/curve_source.hpp"
#include "vkspline/gpu/error.hpp"
#include "vkspline/gpu/evaluator.hpp"
#include "vkspline/gpu/frames.hpp"
#include "vkspline/gpu/loader.hpp"
#include "vkspline/gpu/memory.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/resident_pieces.hpp"
#include "vkspline/gpu/subdivider.hpp"
#include "vkspline/gpu/tessellator.hpp"
#include "vkspline/gpu/unique.hpp"
