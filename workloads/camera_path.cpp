#include "workloads/camera_path.h"

#include <cmath>
#include <numbers>

#include "core/check.h"

namespace vpsim {

CameraPose OrbitPose(const double center[3], double radius,
                     double elevation_radians, int frame, int frame_count) {
  VPSIM_CHECK(frame_count > 0);
  VPSIM_CHECK(radius > 0.0 && std::isfinite(radius));
  VPSIM_CHECK(std::fabs(elevation_radians) < std::numbers::pi / 2);
  // Wrap before converting to an angle so that a long run's frame numbers do
  // not lose precision in the product with 2 pi.
  int step = frame % frame_count;
  if (step < 0) step += frame_count;
  const double azimuth =
      2.0 * std::numbers::pi * static_cast<double>(step) / frame_count;
  const double horizontal = radius * std::cos(elevation_radians);
  CameraPose pose{};
  pose.eye[0] = center[0] + horizontal * std::sin(azimuth);
  pose.eye[1] = center[1] + radius * std::sin(elevation_radians);
  pose.eye[2] = center[2] + horizontal * std::cos(azimuth);
  for (int axis = 0; axis < 3; ++axis) pose.target[axis] = center[axis];
  pose.up[0] = 0.0;
  pose.up[1] = 1.0;
  pose.up[2] = 0.0;
  return pose;
}

double BoundingRadius(const Mesh& mesh, double center[3]) {
  const BoundingBox box = ComputeBoundingBox(mesh);
  double squared = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    center[axis] = 0.5 * (box.min[axis] + box.max[axis]);
    const double half = 0.5 * (box.max[axis] - box.min[axis]);
    squared += half * half;
  }
  return std::sqrt(squared);
}

}  // namespace vpsim
