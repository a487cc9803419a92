// The whole public API of vkspline: vkspline::core and vkspline::gpu (docs/API.md).
#pragma once

#include "vkspline/core.hpp"
#include "vkspline/gpu.hpp"
