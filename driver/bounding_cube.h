// The bounding cube that normalises geometry to [-1, 1]^3 (§3: "a
// minimum-sized cube has been constructed to cover the whole object ... each
// axis has been normalized to the range [-1.0, 1.0]"). Axis-aligned: centre of
// the bounding box, half the longest side. Computed once for static buffer
// geometry.
#ifndef VPSIM_DRIVER_BOUNDING_CUBE_H_
#define VPSIM_DRIVER_BOUNDING_CUBE_H_

#include <cstddef>

#include "core/status.h"

namespace vpsim {

struct BoundingCube {
  double center[3] = {0, 0, 0};
  double half_extent = 1;  // > 0; a single point gets 1
  // Column-major object_from_normalized = translate(center) * scale(h).
  void ObjectFromNormalized(double m[16]) const;
};

// Over positions[i * stride + 0..2] for i in [0, count). A non-finite
// coordinate is an error naming the vertex.
Status ComputeBoundingCube(const float* positions, size_t stride_floats,
                           size_t count, BoundingCube* cube);

}  // namespace vpsim

#endif  // VPSIM_DRIVER_BOUNDING_CUBE_H_
