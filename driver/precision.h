// How many bits a vertex stream needs for a requested screen accuracy.
//
// Two answers, and the driver uses the larger:
//  - the paper's §3.5 formula, m = n + 3 + ceil(log2(1 + far / d)), with
//    n = screen_bits (§4.3, plus sub-pixel bits for a tolerance below a pixel)
//    and d the distance of the nearest visible point of the object (§4.2: the
//    larger of W_min over the bounding cube's corners and the near plane), and
//    "far" the full scale of w in the chip's normalisation (§3.4 measures d
//    "where the distance of the farthest point is 1.0"; precision.cpp);
//  - a bound from this chip's actual arithmetic (transform_unit.h: |error| <=
//    3 LSB per clip coordinate, scaled by the row exponents; clip_divide_unit.h:
//    one rounding of 2^-(G+1) px), evaluated with the real matrix and viewport.
// §3.5 assumes the object fills the screen; when it is larger (the camera
// close to it) or the matrix entries are large, the paper's count falls
// short and the difference is added as guard bits (counted per draw), so the
// guarantee holds: every vertex inside the view volume lands within the
// tolerance of its exact window position. Issue 3 replaces the paper's count
// with a tighter one; this file is where it goes.
#ifndef VPSIM_DRIVER_PRECISION_H_
#define VPSIM_DRIVER_PRECISION_H_

#include "chip_model/clip_divide_unit.h"
#include "chip_model/transform_unit.h"

namespace vpsim {

// §4.3: max(ceil(log2 W), ceil(log2 H)), plus ceil(log2(1 / tolerance)) sub-pixel
// bits when the tolerance is below one pixel. tolerance_px > 0.
int ScreenBits(int width, int height, double tolerance_px);

// §4.2: the clip w range of the bounding cube [-1, 1]^3 under the matrix (w is
// affine, so the corners bound it).
struct CubeDepth {
  double w_min = 0;
  double w_max = 0;
};
CubeDepth CubeClipDepth(const double clip_from_normalized[16]);

// Near and far plane distances of a projection (column-major GL matrix): a
// perspective frustum gives them from its third row; anything else (an
// orthographic projection, w = 1) gives near = far = 1, so that far / d = 1.
struct DepthPlanes {
  double near_distance = 1;
  double far_distance = 1;
  bool perspective = false;
};
DepthPlanes ProjectionPlanes(const double projection[16]);

// §3.5 literally.
int PaperBits(int screen_bits, double far_distance, double nearest_distance);

// The smallest n in [2, 32] for which the chip's own error bound keeps every
// inside vertex within tolerance_px (Euclidean, window x and y), or 33 if none
// does. nearest_w > 0 bounds the clip w of every vertex inside the volume.
int BoundBits(const double clip_from_normalized[16], const Viewport& viewport,
              double tolerance_px, double nearest_w);

// The bound's window error (pixels, Euclidean) for a given n: what BoundBits
// solves, exposed for tests and reports.
double BoundErrorPx(const double clip_from_normalized[16],
                    const Viewport& viewport, int bits, double nearest_w);

struct UniformPlan {
  int bits = 0;        // what the stream is sent with
  int paper_bits = 0;  // §3.5, "far" = the chip's w scale (precision.cpp)
  int paper_bits_far_plane = 0;  // §3.5 with the literal far plane
  int bound_bits = 0;  // the chip's own bound (33: not reachable)
  int guard_bits = 0;  // bits added to the paper's count
  bool reachable = true;  // false: even 32 bits cannot meet the tolerance
  int screen_bits = 0;
  double nearest_distance = 0;
};

UniformPlan PlanUniform(const double projection[16],
                        const double clip_from_normalized[16],
                        const Viewport& viewport, double tolerance_px);

}  // namespace vpsim

#endif  // VPSIM_DRIVER_PRECISION_H_
