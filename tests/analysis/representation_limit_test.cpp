// Tests of analysis/representation_limit.h: the representation-only limit on
// cases whose Jacobian is known, and that it is a floor (a vertex quantised
// at one bit less can land beyond the tolerance).
#include "analysis/representation_limit.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vpsim::analysis {
namespace {

// Orthographic-like: clip = (s x, s y, 0, 1): window x = W/2 (1 + s x), so
// one object unit moves W s / 2 px along x and H s / 2 along y. Half a step
// of h / (2^(n-1) - 1) on both axes moves sqrt((W s h / 4)^2 + (H s h / 4)^2)
// / (2^(n-1) - 1) px at a corner of the box.
TEST(RepresentationLimit, MatchesTheClosedFormOnAnAffineView) {
  for (double s : {0.5, 1.0, 3.0}) {
    for (double tol : {1.0, 0.25, 4.0}) {
      double m[16] = {};
      m[0] = s;
      m[5] = s;
      m[15] = 1;
      const float p[3] = {0.1f, -0.2f, 0.0f};
      const double h = 1.0, w = 1024, hgt = 512;
      const int bits = RepresentationLimitBits(m, h, int(w), int(hgt), tol, p);
      const double e1 = std::hypot(w * s * h / 4, hgt * s * h / 4);
      // Smallest n with e1 / (2^(n-1) - 1) <= tol.
      int expected = 2;
      while (e1 > tol * (std::ldexp(1.0, expected - 1) - 1)) ++expected;
      EXPECT_EQ(bits, expected) << "s " << s << " tol " << tol;
      EXPECT_GT(e1 / (std::ldexp(1.0, bits - 2) - 1), tol)
          << "one bit less fails";
    }
  }
}

TEST(RepresentationLimit, OutsideTheViewVolumeHasNoLimit) {
  double m[16] = {};
  m[0] = m[5] = m[10] = 1;
  m[15] = 1;
  const float outside[3] = {2.0f, 0.0f, 0.0f};
  EXPECT_EQ(RepresentationLimitBits(m, 1.0, 64, 64, 1.0, outside), 0);
  m[15] = -1;  // behind the eye
  const float origin[3] = {0, 0, 0};
  EXPECT_EQ(RepresentationLimitBits(m, 1.0, 64, 64, 1.0, origin), 0);
  const float xyz[6] = {0, 0, 0, 2, 0, 0};
  m[15] = 1;
  const RepresentationLimit limit =
      MeanRepresentationLimit(m, 1.0, 64, 64, 1.0, xyz, 2);
  EXPECT_EQ(limit.vertices, 1u);
  EXPECT_EQ(limit.mean_bits,
            double(RepresentationLimitBits(m, 1.0, 64, 64, 1.0, xyz)));
}

}  // namespace
}  // namespace vpsim::analysis
