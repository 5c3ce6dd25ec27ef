// The colour contract at GL's switches (analysis/lighting_reference.h,
// ColourErrorLsb): within LightingBranchMargin of the specular N.L > 0
// switch or the spot cone's edge, either side is accepted; beyond it only
// GL's.
#include "analysis/lighting_reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/lighting_state.h"

namespace vpsim::analysis {
namespace {

// One white directional light along +x, specular material, infinite viewer:
// a normal in the xz plane at angle a from +z has N.L = sin(a), and with the
// specular on its colour jumps by (N.H)^s, N.H = cos(45 deg - a) ~ 0.71.
LightingState Grazing() {
  LightingState s;
  s.lighting = true;
  s.global_ambient = {0, 0, 0, 1};
  s.front.ambient = {0, 0, 0, 1};
  s.front.diffuse = {0.5, 0.5, 0.5, 1};
  s.front.specular = {1, 1, 1, 1};
  s.front.shininess = 1;
  LightSourceState& l = s.lights[0];
  l.enabled = true;
  l.position = {1, 0, 0, 0};
  l.diffuse = {1, 1, 1, 1};
  l.specular = {1, 1, 1, 1};
  return s;
}

void Normal(double n_dot_l, double n[3]) {
  n[0] = n_dot_l;
  n[1] = 0;
  n[2] = std::sqrt(1 - n_dot_l * n_dot_l);
}

TEST(LightingContract, EitherSideOfTheSpecularSwitchWithinTheMargin) {
  const LightingState s = Grazing();
  const double eye[3] = {0, 0, -5}, white[4] = {1, 1, 1, 1};
  const double margin = LightingBranchMargin(8);
  EXPECT_EQ(margin, 1.0 / 1024);
  for (const double ndotl :
       {0.0, 0.5 * margin, -0.5 * margin, margin, -margin}) {
    double n[3];
    Normal(ndotl, n);
    // The colours with the switch on and off: what a chip whose N.L is off
    // by up to the margin may give.
    LightingState on = s, off = s;
    off.front.specular = {0, 0, 0, 1};
    double n_on[3];
    Normal(std::fabs(ndotl) + 1e-12, n_on);  // N.L > 0: specular on
    double c_on[4], c_off[4], ref[4];
    LightVertexReference(on, eye, n_on, white, c_on);
    LightVertexReference(off, eye, n, white, c_off);
    LightVertexReference(s, eye, n, white, ref);
    // The jump is most of the specular term: ~180 LSB at 8 bits.
    EXPECT_GT(std::fabs(c_on[0] - c_off[0]) * 255, 150) << ndotl;
    int choices = 0;
    EXPECT_LE(ColourErrorLsb(s, eye, n, white, c_off, 8, &choices), 1.0)
        << ndotl;
    EXPECT_EQ(choices, 2) << ndotl;
    // N.L within 1e-12 of the normal's: the on colour within 1 LSB too.
    EXPECT_LE(ColourErrorLsb(s, eye, n, white, c_on, 8), 1.0) << ndotl;
    // And GL's own colour, of course.
    EXPECT_LE(ColourErrorLsb(s, eye, n, white, ref, 8), 1e-12) << ndotl;
  }
}

TEST(LightingContract, OnlyGlsSideBeyondTheMargin) {
  const LightingState s = Grazing();
  const double eye[3] = {0, 0, -5}, white[4] = {1, 1, 1, 1};
  const double margin = LightingBranchMargin(8);
  for (const double ndotl : {2 * margin, -2 * margin, 0.3, -0.3}) {
    double n[3];
    Normal(ndotl, n);
    double ref[4], other[4];
    LightVertexReference(s, eye, n, white, ref);
    // The other side of the switch: GL's colour plus or minus the specular
    // term (N.H)^1, H = (L + (0, 0, 1)) / sqrt(2), which N.L > 0 decides.
    const double spec = std::max(0.0, (n[0] + n[2]) / std::sqrt(2.0));
    for (int k = 0; k < 3; ++k)
      other[k] = std::clamp(ref[k] + (ndotl > 0 ? -spec : spec), 0.0, 1.0);
    other[3] = ref[3];
    int choices = 0;
    EXPECT_LE(ColourErrorLsb(s, eye, n, white, ref, 8, &choices), 1e-12);
    EXPECT_EQ(choices, 1) << ndotl;
    EXPECT_GT(ColourErrorLsb(s, eye, n, white, other, 8), 100) << ndotl;
  }
}

TEST(LightingContract, EitherSideOfTheSpotConesEdgeWithinTheMargin) {
  LightingState s;
  s.lighting = true;
  s.global_ambient = {0, 0, 0, 1};
  s.front.ambient = {0, 0, 0, 1};
  s.front.diffuse = {1, 1, 1, 1};
  LightSourceState& l = s.lights[0];
  l.enabled = true;
  l.position = {0, 0, 0, 1};  // at the origin, pointing down -z
  l.spot_direction = {0, 0, -1};
  l.spot_cutoff = 30;
  l.diffuse = {1, 1, 1, 1};
  const double white[4] = {1, 1, 1, 1}, n[3] = {0, 0, 1};
  const double margin = LightingBranchMargin(8);
  const double cutoff = M_PI / 6;
  for (const double offset :
       {0.0, 0.5 * margin, -0.5 * margin, 3 * margin, -3 * margin}) {
    // A vertex on the plane z = -1 whose spot cosine is cos(cutoff) + offset.
    const double c = std::cos(cutoff) + offset;
    const double r = std::sqrt(1 - c * c) / c;
    const double eye[3] = {r, 0, -1};
    double ref[4];
    LightVertexReference(s, eye, n, white, ref);
    double dark[4] = {0, 0, 0, 1}, lit[4];
    // Inside the cone the vertex is lit by N.L = cos (spot exponent 0).
    for (int k = 0; k < 3; ++k) lit[k] = c;
    lit[3] = 1;
    int choices = 0;
    const double e_dark = ColourErrorLsb(s, eye, n, white, dark, 8, &choices);
    const double e_lit = ColourErrorLsb(s, eye, n, white, lit, 8);
    if (std::fabs(offset) <= margin) {
      EXPECT_EQ(choices, 2) << offset;
      EXPECT_LE(e_dark, 1e-9) << offset;
      EXPECT_LE(e_lit, 1e-9) << offset;
    } else {
      EXPECT_EQ(choices, 1) << offset;
      EXPECT_GT(offset > 0 ? e_dark : e_lit, 100) << offset;
    }
  }
}

}  // namespace
}  // namespace vpsim::analysis
