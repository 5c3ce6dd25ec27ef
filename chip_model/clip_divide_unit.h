// Clip test, homogeneous divide and viewport (§3.4), after the transform unit.
//
// Fixed point. A vertex is inside the view volume when W > 0 and
// -w <= x, y, z <= w, tested exactly on the integer clip coordinates (with
// their row exponents). Vertices outside are flagged clipped and not divided:
// the chip's clipper would replace them, and the accuracy contract covers the
// vertices that survive. For the others the divide and the viewport are one
// exactly rounded quotient per coordinate:
//   x_window * 2^G = (x_vp + w_vp/2) 2^G + round((w_vp/2) 2^G * X 2^(e_x - e_w) / W)
// GL viewports are integers, so (x_vp + w_vp/2) 2^G and (w_vp/2) 2^G are exact
// integers for G >= 1 and the only error the stage adds is that one rounding,
// 2^-(G+1) pixels. Depth uses the depth range quantised to kDepthFractionBits.
// The divider's output width is set by the screen, not by the vertex width:
// a vertex that needs few bits (a small object) still lands anywhere on the
// screen, and that offset is exact (§4.3, Figure 3: "the extra screen offset
// will be added in the final viewport transformation step").
//
// Float32 baseline: the same stages in IEEE single precision, in the order a
// float T&L unit (and Mesa) evaluates them.
#ifndef VPSIM_CHIP_MODEL_CLIP_DIVIDE_UNIT_H_
#define VPSIM_CHIP_MODEL_CLIP_DIVIDE_UNIT_H_

#include <cstddef>
#include <cstdint>

#include "chip_model/transform_unit.h"

namespace vpsim {

inline constexpr int kWindowFractionBits = 8;  // G: output x, y in 1/256 px
inline constexpr int kDepthFractionBits = 24;  // window z in 2^-24
// Viewports are limited like GL's MAX_VIEWPORT_DIMS so the products fit.
inline constexpr int kMaxViewportDim = 16384;

struct Viewport {
  int x = 0, y = 0, width = 1, height = 1;
  double depth_near = 0.0, depth_far = 1.0;
};

// Where the stage writes: window coordinates (pixels, depth range), clip w,
// and whether the vertex was clipped. Arrays of the batch's count.
struct WindowBatch {
  double* x;
  double* y;
  double* z;
  double* w;
  uint8_t* clipped;
};

// Returns the number of vertices clipped.
size_t ClipDivideViewportFixed(const FixedTransform& t, const Viewport& vp,
                               size_t count, const FixedClipBatch& clip,
                               const WindowBatch& out);

size_t ClipDivideViewportFloat(const Viewport& vp, size_t count, const float* cx,
                               const float* cy, const float* cz, const float* cw,
                               const WindowBatch& out);

// The clip test alone, for a run that asks only for cycles and bytes
// (Chip::set_timing_only): the same exact decision as the functions above
// (the same code), without the divide and viewport. clipped[i] = 1 outside
// the view volume; returns how many.
size_t ClipTestFixed(const FixedTransform& t, size_t count, const FixedClipBatch& clip,
                     uint8_t* clipped);
size_t ClipTestFloat(size_t count, const float* cx, const float* cy, const float* cz,
                     const float* cw, uint8_t* clipped);

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_CLIP_DIVIDE_UNIT_H_
