// Position error of the chip's output against the double-precision reference
// (analysis/reference_pipeline.h), per frame: the screen-space numbers the
// accuracy contract is checked with (DESIGN.md, "Accuracy contract") and the
// object-space numbers of the paper's Table 1 (§8).
//
// What is measured, per vertex that is inside per the reference and not
// clipped by the chip ("compared"):
//  - screen error: Euclidean distance in window x, y, pixels. Over tolerance
//    means strictly greater than tolerance_px: an error of exactly the
//    tolerance meets the contract.
//  - depth error: |z_chip - z_ref| in window depth units (the depth range).
//    The contract does not bound it; it is reported.
//  - object-space error (Table 1): 3D distance in normalised device
//    coordinates. The paper measures "in transformed object space ... the
//    normalized transformed object space is in the range [-1.0, +1.0]" (§8);
//    NDC is that space for everything the viewer sees. The chip only outputs
//    window coordinates, so its NDC is recovered by inverting the viewport,
//    x_ndc = 2 (x_w - x_vp) / width - 1 (GL 2.1 §2.11.1); only differences
//    enter the distance, so dx_ndc = 2 dx_w / width, dy_ndc = 2 dy_w / height,
//    dz_ndc = 2 dz_w / |far - near|, and the viewport origin is not needed.
//    With depth_near == depth_far window z carries no NDC z at all; the z
//    term is then 0 (the depth error above still shows any z deviation).
//    The paper's baseline is single-precision float, ours is double: our
//    numbers include the float32 path's own error where that is what is run.
//  - a non-finite chip value is an infinite error (counted over tolerance,
//    max and rms become inf), never skipped.
//
// Clip mismatches: a vertex inside per the reference but clipped by the chip,
// or outside per the reference but not clipped. A chip that meets the contract
// may still classify a vertex differently when the vertex lies within its
// error of a clip plane, so those are counted apart
// (clip_boundary_disagreements) and not as mismatches. "Within its error of a
// clip plane" is, in reference NDC, within the clip cube grown by eps and
// outside the cube shrunk by eps, per axis:
//    eps_x = 2 tolerance_px / width, eps_y = 2 tolerance_px / height
//    (exactly the tolerance, converted to NDC), and
//    eps_z = max(eps_x, eps_y): the contract does not bound depth; the chip
//    carries z at the width it chose for x and y, so the near and far planes
//    get the coarser of the two screen margins. A convention, not a bound.
// A vertex with w <= 0 per the reference is never near a boundary (for a
// perspective projection it is at least the near distance from the near
// plane), so a chip that does not clip it is a mismatch.
#ifndef VPSIM_ANALYSIS_ERROR_METRICS_H_
#define VPSIM_ANALYSIS_ERROR_METRICS_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/reference_pipeline.h"

namespace vpsim::analysis {

// What the chip outputs per vertex: window coordinates (x, y in pixels, z in
// depth-range units), clip w, and whether the chip clipped the vertex. The
// position of a clipped vertex is not read.
struct ChipVertex {
  double x = 0, y = 0, z = 0, w = 0;
  bool clipped = false;
};

struct ScreenError {
  // Vertices inside per the reference and not clipped by the chip: the ones
  // every error below is taken over.
  uint64_t compared = 0;
  // Classification differs and the vertex is not near a clip plane (above).
  uint64_t clip_mismatches = 0;
  // Classification differs within eps of a clip plane: allowed, reported.
  uint64_t clip_boundary_disagreements = 0;
  double max_px = 0, rms_px = 0;  // window x, y distance, pixels
  uint64_t over_tolerance = 0;    // distance > tolerance_px
  double max_depth_error = 0;     // |z_chip - z_ref|, window depth units
  double object_rms = 0, object_max = 0;  // Table 1 "object space", NDC units

  // One line, for logs.
  std::string BriefReport() const;
  // One field per line with units.
  std::string FullReport() const;
};

// Sums several draws into one frame's result: max over all draws, rms over
// all compared vertices of the frame (not an average of per-draw rms). Each
// draw brings its own viewport and tolerance, as a frame may change them
// between draws.
class ErrorAccumulator {
 public:
  // reference and chip hold the same count vertices, in the same order.
  // CHECKs reference.size() == count, viewport_width > 0 and
  // viewport_height > 0 (a zero-sized viewport has no pixels to be accurate
  // in; the scene loader rejects it), and tolerance_px >= 0.
  void Add(const std::vector<WindowVertex>& reference, const ChipVertex* chip,
           size_t count, double viewport_width, double viewport_height,
           double depth_near, double depth_far, double tolerance_px);
  ScreenError Result() const;
  // At a frame boundary.
  void Reset();

 private:
  ScreenError sums_;  // counts and maxima; rms fields unused until Result()
  double sum_squared_px_ = 0;
  double sum_squared_object_ = 0;
};

// One draw: ErrorAccumulator::Add then Result().
ScreenError CompareScreen(const std::vector<WindowVertex>& reference,
                          const ChipVertex* chip, size_t count,
                          double viewport_width, double viewport_height,
                          double depth_near, double depth_far,
                          double tolerance_px);

}  // namespace vpsim::analysis

#endif  // VPSIM_ANALYSIS_ERROR_METRICS_H_
