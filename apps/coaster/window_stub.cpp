// Built when GLFW or Dear ImGui is missing: main() never opens a window then (it says so and
// renders off screen), so this is only reached by a caller that ignores that.
#include <iostream>

#include "session.hpp"

namespace vks::coaster {

int run_window(const CoasterOptions&, Scene&) {
  std::cerr << "vkspline_coaster: this build has no window support (install libglfw3-dev and "
               "libimgui-dev, then rebuild)\n";
  return 1;
}

}  // namespace vks::coaster
