// The bits that representation error alone needs (§3.1), per vertex: the
// floor under any bound on the chip's arithmetic, which issue 3 asks the
// planner's average to be compared with.
//
// A coordinate sent with n bits is the normalised u = raw / (2^(n-1) - 1)
// (stream_format.h), so quantising moves a vertex by at most half a step,
// h / (2(2^(n-1) - 1)) object units per axis (h: the bounding cube's half
// extent). Through the exact projection that displacement moves the window
// position by J delta, J the 2x3 Jacobian of window x, y with respect to the
// object position: J_xj = (W/2) (M_xj - ndc_x M_wj) / w (M = clip_from_object).
// The largest |J delta| over the box |delta_j| <= step/2 is at one of its
// corners (the norm is convex). The limit is the smallest n in [2, 32] for
// which it is within the tolerance (Euclidean, as the guarantee): every
// arithmetic error on top of it (the matrix's, the sum's, the divide's) only
// adds, so no bound that keeps the guarantee can ask for fewer bits for that
// vertex. Vertices outside the view volume have no limit (0).
#ifndef VPSIM_ANALYSIS_REPRESENTATION_LIMIT_H_
#define VPSIM_ANALYSIS_REPRESENTATION_LIMIT_H_

#include <cstddef>
#include <cstdint>

namespace vpsim::analysis {

// 0 outside the view volume, else n in [2, 32], or 33 if even 32 bits do not
// meet the tolerance. clip_from_object column-major.
int RepresentationLimitBits(const double clip_from_object[16],
                            double half_extent, int width, int height,
                            double tolerance_px, const float position[3]);

struct RepresentationLimit {
  uint64_t vertices = 0;  // inside the view volume
  double mean_bits = 0;   // mean of RepresentationLimitBits over them
};
// Over positions_xyz[3 i .. 3 i + 2], i < count.
RepresentationLimit MeanRepresentationLimit(const double clip_from_object[16],
                                            double half_extent, int width,
                                            int height, double tolerance_px,
                                            const float* positions_xyz,
                                            size_t count);

}  // namespace vpsim::analysis

#endif  // VPSIM_ANALYSIS_REPRESENTATION_LIMIT_H_
