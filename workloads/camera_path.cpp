#include "workloads/camera_path.h"

#include <algorithm>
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

namespace {

// Hermite basis on [0, 1] with tangents scaled to the segment's length.
double Hermite(double p0, double p1, double m0, double m1, double t) {
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * m0 +
         (-2 * t3 + 3 * t2) * p1 + (t3 - t2) * m1;
}

// The pose's 9 numbers, eye, target, up.
double Component(const CameraPose& pose, int i) {
  return i < 3 ? pose.eye[i] : i < 6 ? pose.target[i - 3] : pose.up[i - 6];
}
void SetComponent(CameraPose* pose, int i, double v) {
  (i < 3 ? pose->eye[i] : i < 6 ? pose->target[i - 3] : pose->up[i - 6]) = v;
}

}  // namespace

CameraPose FlyThroughPose(std::span<const CameraKey> keys,
                          CameraInterpolation interpolation, double frame) {
  VPSIM_CHECK(!keys.empty());
  if (!(frame > keys.front().frame)) return keys.front().pose;
  if (frame >= keys.back().frame) return keys.back().pose;
  // The segment [keys[k], keys[k + 1]) holding frame, by bisection: a long
  // path is evaluated once per frame.
  const auto after = std::upper_bound(
      keys.begin(), keys.end(), frame,
      [](double f, const CameraKey& key) { return f < key.frame; });
  const size_t k = size_t(after - keys.begin()) - 1;
  const CameraKey& a = keys[k];
  const CameraKey& b = keys[k + 1];
  const double span = b.frame - a.frame;
  VPSIM_CHECK(span > 0);
  const double t = (frame - a.frame) / span;
  CameraPose pose{};
  for (int i = 0; i < 9; ++i) {
    const double p0 = Component(a.pose, i), p1 = Component(b.pose, i);
    if (interpolation == CameraInterpolation::kLinear) {
      SetComponent(&pose, i, p0 + (p1 - p0) * t);
      continue;
    }
    // Tangents per frame: central differences over the neighbouring keys,
    // one-sided at the ends; times the span for the unit parameter.
    auto tangent = [&](size_t j) {
      const size_t lo = j == 0 ? 0 : j - 1;
      const size_t hi = j + 1 == keys.size() ? j : j + 1;
      return (Component(keys[hi].pose, i) - Component(keys[lo].pose, i)) /
             (keys[hi].frame - keys[lo].frame);
    };
    SetComponent(&pose, i,
                 Hermite(p0, p1, tangent(k) * span, tangent(k + 1) * span, t));
  }
  return pose;
}

bool ValidLookAt(const CameraPose& pose) {
  double f[3], length = 0, up = 0;
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(pose.eye[i]) || !std::isfinite(pose.target[i]) ||
        !std::isfinite(pose.up[i])) {
      return false;
    }
    f[i] = pose.target[i] - pose.eye[i];
    length += f[i] * f[i];
    up += pose.up[i] * pose.up[i];
  }
  if (!(length > 0) || !(up > 0)) return false;
  const double s[3] = {f[1] * pose.up[2] - f[2] * pose.up[1],
                       f[2] * pose.up[0] - f[0] * pose.up[2],
                       f[0] * pose.up[1] - f[1] * pose.up[0]};
  const double cross = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
  return cross > 1e-12 * length * up;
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

void LookAt(const CameraPose& pose, double m[16]) {
  double f[3], s[3], u[3];
  for (int i = 0; i < 3; ++i) f[i] = pose.target[i] - pose.eye[i];
  const double fl = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (double& v : f) v /= fl;
  s[0] = f[1] * pose.up[2] - f[2] * pose.up[1];
  s[1] = f[2] * pose.up[0] - f[0] * pose.up[2];
  s[2] = f[0] * pose.up[1] - f[1] * pose.up[0];
  const double sl = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  for (double& v : s) v /= sl;
  u[0] = s[1] * f[2] - s[2] * f[1];
  u[1] = s[2] * f[0] - s[0] * f[2];
  u[2] = s[0] * f[1] - s[1] * f[0];
  const double rows[3][3] = {{s[0], s[1], s[2]}, {u[0], u[1], u[2]}, {-f[0], -f[1], -f[2]}};
  for (int i = 0; i < 16; ++i) m[i] = 0;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[c * 4 + r] = rows[r][c];
    m[12 + r] = -(rows[r][0] * pose.eye[0] + rows[r][1] * pose.eye[1] +
                  rows[r][2] * pose.eye[2]);
  }
  m[15] = 1;
}

}  // namespace vpsim
