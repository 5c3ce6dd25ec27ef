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
//    kTransformErrorLsb per clip coordinate, scaled by the row exponents; clip_divide_unit.h:
//    one rounding of 2^-(G+1) px), evaluated with the real matrix and viewport.
// §3.5 assumes the object fills the screen; when it is larger (the camera
// close to it) or the matrix entries are large, the paper's count falls
// short and the difference is added as guard bits (counted per draw), so the
// guarantee holds: every vertex inside the view volume lands within the
// tolerance of its exact window position.
//
// NodeBound (issue 3) is the tighter bound the view-dependent planner uses:
// the same chip arithmetic, but evaluated per octree node with the matrix the
// chip will actually use instead of worst cases (see NodeBound below).
#ifndef VPSIM_DRIVER_PRECISION_H_
#define VPSIM_DRIVER_PRECISION_H_

#include <cmath>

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

// A box of normalised coordinates ([-1, 1]^3 is the bounding cube), e.g. an
// octree node's vertex bounds.
struct NormalizedBox {
  double lo[3] = {-1, -1, -1};
  double hi[3] = {1, 1, 1};
};

// The chip's window error for the vertices of one box, per vertex width n,
// from the quantised matrix the chip builds (QuantizeTransform is
// deterministic, so the driver knows it exactly). In units of a row's LSB
// L_i = 2^(e_i - (n-1)), with r the unquantised row scaled to raws, m^ its
// rounded entries, t and T^ the translation unrounded and rounded, v the
// vertex (v = u (1 - 2^-(n-1)), u its normalised coordinate) and q its raws
// (|q_j - v_j 2^(n-1)| <= 1/2), the chip's C_i differs from the exact clip
// coordinate by exactly
//   sum_j (m^_ij - r_ij) v_j + (T^_i - t_i)     known, affine in v
//   + sum_j m^_ij (q_j - v_j 2^(n-1)) / 2^(n-1)  <= 1/2 sum_j |m^_ij| / 2^(n-1)
//   + the sum's one rounding                     <= 1/2 2^-X (X =
//                                                 kClipExtraFractionBits),
// so over the box the first term is bounded by its value at the centre plus
// sum_j |m^_ij - r_ij| times the half size, instead of transform_unit.h's
// worst case 3/2 + 2^-(X+1), and the vertex term uses the row's actual sum
// instead of 1 (no loss from the power-of-two row scale). Per axis the window
// error is (W/2) (dX + |ndc| dw) / (w - dw) plus the viewport's rounding, with
// |ndc| bounded by the box's clip range over its nearest w where that is
// below 1 (§4.2's projected size, per node), and the axes combined as the
// Euclidean norm (the tolerance is Euclidean). Every term is an upper bound,
// so the guarantee of BoundErrorPx holds; the bound is not monotone in n
// (rounding errors of the entries differ per n), so Bits() scans upward and
// returns the first n that meets the tolerance.
//
// Guard bits for depth. The tolerance is on window x and y, but the chip's
// clip test also decides on z at the near and far planes: with the few bits
// x and y need, a vertex near those planes can fall on the other side of
// one (a clip mismatch, not a position error). Where the box's exact z / w
// range (from its corners) comes within the depth error of +-1, Bits() also
// requires that depth error (NDC) to be within 2 tolerance / max(W, H), the
// tolerance in NDC of the larger screen side, so any vertex the chip and the
// exact pipeline classify differently is within the tolerance of the plane
// (analysis/error_metrics.h counts those as boundary disagreements). Nodes
// away from the depth planes pay nothing for it.
class NodeBound {
 public:
  NodeBound(const double clip_from_normalized[16], const Viewport& viewport,
            double tolerance_px);
  // Window error bound (pixels, Euclidean) of the box's vertices at n bits
  // when every kept one has clip w >= nearest_w; INFINITY if the w error
  // could reach nearest_w.
  double ErrorPx(const NormalizedBox& box, int bits, double nearest_w) const;
  // Bound on |z^/w^ - z/w| (NDC) under the same assumptions.
  double DepthErrorNdc(const NormalizedBox& box, int bits, double nearest_w) const;
  // Smallest n in [2, 32] with ErrorPx <= tolerance (and the depth guard
  // above), or 33.
  int Bits(const NormalizedBox& box, double nearest_w) const;
  // §5.1's LIMIT: whether every vertex of the box, sent at n bits as one
  // point of the box (its raws' midpoint, the centre of a kSpatialBlock of
  // delta width 0), still meets the tolerance and the depth guard. The
  // snapped vertex is off its own raws by at most the box's half extent in
  // raws plus one (the raws' and the midpoint's roundings) per coordinate;
  // the bound adds that, through each row's actual entries, to the
  // vertex's representation error.
  bool CentreMeets(const NormalizedBox& box, int bits, double nearest_w) const;

 private:
  struct Box {
    double c[3], h[3];  // centre and half size
    double reach[2];    // bound on |X|, |Y| (exact clip) over the box
    double z_lo, z_hi;  // exact z / w range over the box
  };
  struct Errors {
    double window_px = INFINITY;
    double depth_ndc = INFINITY;
  };
  Box Measure(const NormalizedBox& box) const;
  // snap_lsb: a further error of each vertex coordinate, in raws (LSBs).
  Errors Evaluate(const Box& box, int bits, double nearest_w,
                  double snap_lsb = 0) const;
  bool MeetsDepthGuard(const Box& box, const Errors& e) const;

  struct Row {
    double lsb = 0;         // L_i in clip units
    double delta[3] = {};   // (m^_ij - r_ij) (1 - 2^-(n-1)), per unit of u
    double offset = 0;      // T^_i - t_i, plus a margin for its double rounding
    double vertex_term = 0; // 1/2 sum_j |m^_ij| / 2^(n-1) + 1/2
    double entry_sum = 0;   // sum_j |m^_ij| / 2^(n-1): the cost of one raw off
  };
  Row rows_[33][4];
  double m_[16];
  double half_width_, half_height_;
  double tolerance_px_;
  double depth_tolerance_ndc_;
};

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
