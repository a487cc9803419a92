#include "gpu/detail/subdivision_modes.hpp"

#include <string>

#include "core/error.hpp"

namespace vks::gpu {

const ModeInfo& mode_info(SubdivisionMode mode) {
  for (const ModeInfo& info : kSubdivisionModes) {
    if (info.mode == mode) return info;
  }
  throw_bad_input("unknown subdivision mode " + std::to_string(static_cast<int>(mode)));
}

}  // namespace vks::gpu
