#include "driver/bounding_cube.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace vpsim {

void BoundingCube::ObjectFromNormalized(double m[16]) const {
  for (int i = 0; i < 16; ++i) m[i] = 0;
  m[0] = m[5] = m[10] = half_extent;
  m[12] = center[0];
  m[13] = center[1];
  m[14] = center[2];
  m[15] = 1;
}

Status ComputeBoundingCube(const float* positions, size_t stride_floats,
                           size_t count, BoundingCube* cube) {
  double lo[3] = {INFINITY, INFINITY, INFINITY};
  double hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < count; ++i) {
    const float* p = positions + i * stride_floats;
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(p[a])) {
        return Status::Error("vertex " + std::to_string(i) + " coordinate " +
                             std::to_string(a) + " is not finite");
      }
      lo[a] = std::min(lo[a], double(p[a]));
      hi[a] = std::max(hi[a], double(p[a]));
    }
  }
  BoundingCube c;
  if (count > 0) {
    double half = 0;
    for (int a = 0; a < 3; ++a) {
      c.center[a] = 0.5 * (lo[a] + hi[a]);
      half = std::max(half, 0.5 * (hi[a] - lo[a]));
    }
    c.half_extent = half > 0 ? half : 1.0;
  }
  *cube = c;
  return Status::Ok();
}

}  // namespace vpsim
