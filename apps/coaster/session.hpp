// What both front ends (headless and window) share: the GPU context for the coaster, the
// curve resident on it, the track mesh, and the validation account.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "options.hpp"
#include "scene.hpp"
#include "track_mesh.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/resident_curve.hpp"

namespace vks::coaster {

// Counts validation messages, including those of the context's destruction (which arrive
// after the context can no longer list them).
struct ValidationCounter {
  std::atomic<std::size_t> count{0};
};

// The context options for the coaster: validation and device from the command line.
gpu::ContextOptions context_options(const CoasterOptions& options,
                                    const std::shared_ptr<ValidationCounter>& counter);

// Throws NoDeviceError when the context's queue cannot run graphics work (the coaster draws
// on the queue that engine/gpu chose for compute; on lavapipe and desktop GPUs the first
// compute family also does graphics).
void require_graphics_queue(const gpu::Context& context);

// One line about the ride for the log: track, basis, length, heights, mesh.
std::string describe(const Scene& scene);
std::string describe(const TrackMesh& mesh);

// The exit status after a run: 3 when validation was on and reported anything, else 0.
int validation_status(const CoasterOptions& options, const ValidationCounter& counter);

int run_headless(const CoasterOptions& options, Scene& scene);
int run_window(const CoasterOptions& options, Scene& scene);

// Whether a window could open: DISPLAY or WAYLAND_DISPLAY is set and not empty.
bool has_display();

}  // namespace vks::coaster
