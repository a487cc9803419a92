// The fixture of the GPU pieces tests (pieces_*_test.cpp): the shared GpuTest under one
// suite name, PiecesTest.
#pragma once

#include "gpu_fixture.hpp"

namespace vks::gpu_test {

class PiecesTest : public GpuTest {};

}  // namespace vks::gpu_test
