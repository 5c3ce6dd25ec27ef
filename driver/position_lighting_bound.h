// Position bits that lighting needs (§6 meets §3-§4): with a positional
// (point or spot) light or a local viewer the chip lights each vertex at the
// position it was sent with, so an n-bit position moves L, H, the spot cosine
// and the attenuation, and with them the colour. The screen tolerance alone
// does not bound that (scenes/lit_small.yaml's point and spot lights reached
// 1.36 LSB at view-dependent widths), so the planner takes per octree node
// (and per uniform draw) the larger of the screen bits and these.
//
// The derivation. A b-bit coordinate is off by at most 1/2 of
// 1 / (2^(b-1) - 1) in normalised units (stream_format.h), so the eye-space
// position by at most eps(b) = 1/2 max_signs |M (+-1, +-1, +-1)| / (2^(b-1) -
// 1), M the upper 3x3 of eye_from_vertex (the box [-q/2, q/2]^3 through M,
// exact). With d the distance from the vertex to a light, d_e to the eye, x =
// eps / d, y = eps / d_e (0 for the infinite viewer), and x, y <= 1/8:
//  - the unit light vector moves by <= 2x (|a/|a| - b/|b|| <= 2|a - b| / |a|),
//    so N.L and the spot cosine by <= 2x (|N| <= 1);
//  - the unit eye vector by <= 2y, the half vector H = (L + E) / |L + E| by
//    <= 2 (2x + 2y) / |L + E| <= 8 (x + y) where |L + E| >= 1/2 (shorter ones
//    the chip evaluates on its fallback path; the bound assumes the light is
//    not within 30 degrees of straight behind the vertex as seen from the eye);
//  - a power s of a cosine <= 1 by <= s times its argument's change;
//  - the attenuation 1 / (kc + kl d + kq d^2) by <= 3x of itself (the
//    denominator changes by a factor within ((d -+ eps) / d)^2);
// so light i, with attenuation bound A (at the node's nearest point), spot
// exponent e (0 without a spotlight), largest products P (ambient + diffuse
// + specular), D (diffuse) and S (specular) and shininess s, moves the colour
// by at most
//   1.5 A [(3 [attenuated] + 2 e) P x + 2 D x + 8 s S (x + y)],
// the 1.5 covering the factors evaluated at the moved position (second
// order, x <= 1/8). The sum over lights must stay within 2^-(n+2) for n
// colour bits: the lighting unit keeps its own arithmetic within 2^-(n+2)
// where positions matter (PlanLightingPrecision), and the final rounding
// takes the last 1/2 LSB. Also, for the colour contract at the specular
// N.L > 0 switch and the spot cone's edge (analysis/lighting_reference.h),
// the chip's N.L and spot cosine must be within LightingBranchMargin
// (core/lighting_state.h) of exact: the position's share, 1.5 * 2x, is kept
// within half of it for every light whose specular or spot can switch.
// Conservative: on a test sphere with a point and a spot light
// (tests/api/lighting_plan_test.cpp) it asks for up to 19 bits where the
// screen's own 14 (uniform) and 11.2 (view-dependent, mean) measured 0.50
// and 0.55 LSB; the slack is the 8 (x + y) for the half vector, the power's
// s c^(s-1) <= s and the 1.5.
//
// Where the model stops: a vertex at a light (d = 0) or at the eye needs
// infinitely many bits; the node gets 33 (the planner sends 32 and counts
// the draw unreachable). Normal matrices far from a rotation times a scale
// (condition number above 4) are outside the N.L share the normals take.
#ifndef VPSIM_DRIVER_POSITION_LIGHTING_BOUND_H_
#define VPSIM_DRIVER_POSITION_LIGHTING_BOUND_H_

#include <vector>

#include "chip_model/lighting_unit.h"
#include "driver/precision.h"

namespace vpsim {

class PositionLightingBound {
 public:
  // setup.eye_from_vertex must map normalised coordinates (fixed point).
  explicit PositionLightingBound(const ChipLightingSetup& setup);
  // False: no positional light and no local viewer (or lighting off), so
  // positions do not reach the colour; Bits() is 0.
  bool active() const { return active_; }
  // Fewest position bits in [2, 32] for every vertex of the box, from its
  // nearest distances to the lights and the eye; 33 if even 32 do not do; 0
  // when inactive.
  int Bits(const NormalizedBox& box) const;
  // The same at the box's farthest distances: a lower bound on what any
  // part of the box needs (the planner splits a node while the two differ).
  int BitsAtFarthest(const NormalizedBox& box) const;
  // The largest eye-space position error (as eps above) the colour bound
  // allows for a vertex at normalised u; for a uniform draw the minimum over
  // its vertices gives its bits (BitsForError).
  double AllowedError(const double u[3]) const;
  int BitsForError(double allowed) const;

 private:
  double AllowedError(const NormalizedBox& box, bool farthest) const;

  bool active_ = false;
  double m_[16];
  double error_per_lsb_ = 0;  // eps(b) (2^(b-1) - 1)
  double colour_budget_ = 0;  // 2^-(n+2)
  double branch_margin_ = 0;
  bool local_viewer_ = false;
  struct Light {
    bool positional = false;
    double p[3] = {0, 0, 0};
    double kc = 1, kl = 0, kq = 0;
    double weight_x = 0;    // the factor of x above, without A
    double weight_h = 0;    // 8 s S: the factor of (x + y)
    bool switches = false;  // has a specular switch or a spot edge
  };
  std::vector<Light> lights_;
};

}  // namespace vpsim

#endif  // VPSIM_DRIVER_POSITION_LIGHTING_BOUND_H_
