// Where the camera is: riding the car (eye above the rails along the frame's normal, looking
// along the tangent) or orbiting the track; and the per-frame uniforms it gives.
#pragma once

#include <glm/mat4x4.hpp>

#include "coaster_layout.h"
#include "vkspline/core/vec.hpp"

namespace vks::coaster {

class Scene;

enum class CameraMode { Ride, Orbit };

// An orbit round the track's centre: angles in radians, distance in metres.
struct OrbitCamera {
  double yaw = -2.2;
  double pitch = 0.4;
  double distance = 0.0;  // 0: chosen from the track's size
};

struct CameraPose {
  Vec3 eye{0.0};
  Vec3 forward{1.0, 0.0, 0.0};
  Vec3 up{0.0, 0.0, 1.0};
};

// Vertical field of view of every view.
inline constexpr double kFieldOfViewY = 1.2217304763960306;  // 70 degrees
inline constexpr double kNearPlane = 0.05;                   // m

CameraPose ride_pose(const Scene& scene);
CameraPose orbit_pose(const Scene& scene, const OrbitCamera& orbit);

// World to clip for Vulkan: right-handed view, y flipped for the downward framebuffer, and
// an infinite reverse-Z perspective (depth = near / distance: 1 at the near plane, 0 at
// infinity), which keeps float depth precise from the rails under the eye to the horizon.
glm::dmat4 view_projection(const CameraPose& pose, double aspect);

// The uniforms of one frame: the camera, the sun, the ground.
// The frame's uniforms for a mesh whose positions are relative to `origin` (TrackMesh::origin).
layout::FrameUniforms frame_uniforms(const Scene& scene, const CameraPose& pose, double aspect,
                                     double time, const Vec3& origin);

}  // namespace vks::coaster
