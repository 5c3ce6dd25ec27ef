#include "analysis/representation_limit.h"

#include <algorithm>
#include <cmath>

namespace vpsim::analysis {

int RepresentationLimitBits(const double m[16], double half_extent, int width,
                            int height, double tolerance_px,
                            const float position[3]) {
  const double p[3] = {position[0], position[1], position[2]};
  double clip[4];
  for (int i = 0; i < 4; ++i) {
    clip[i] = m[12 + i] + m[i] * p[0] + m[4 + i] * p[1] + m[8 + i] * p[2];
  }
  const double w = clip[3];
  if (!(w > 0)) return 0;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(clip[i]) > w) return 0;
  }
  // J for one object unit of displacement, pixels.
  double j[2][3];
  const double half[2] = {0.5 * width, 0.5 * height};
  for (int i = 0; i < 2; ++i) {
    const double ndc = clip[i] / w;
    for (int c = 0; c < 3; ++c)
      j[i][c] = half[i] * (m[4 * c + i] - ndc * m[4 * c + 3]) / w;
  }
  // The largest |J s| over the sign corners s, times half a step of one
  // normalised unit (h object units): E1 / (2^(n-1) - 1) pixels at n bits.
  double largest = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const double s[3] = {corner & 1 ? 1.0 : -1.0, corner & 2 ? 1.0 : -1.0,
                         corner & 4 ? 1.0 : -1.0};
    const double ex = j[0][0] * s[0] + j[0][1] * s[1] + j[0][2] * s[2];
    const double ey = j[1][0] * s[0] + j[1][1] * s[1] + j[1][2] * s[2];
    largest = std::max(largest, std::hypot(ex, ey));
  }
  const double e1 = 0.5 * half_extent * largest;
  for (int n = 2; n <= 32; ++n) {
    if (e1 <= tolerance_px * (std::ldexp(1.0, n - 1) - 1.0)) return n;
  }
  return 33;
}

RepresentationLimit MeanRepresentationLimit(const double m[16],
                                            double half_extent, int width,
                                            int height, double tolerance_px,
                                            const float* positions_xyz,
                                            size_t count) {
  RepresentationLimit limit;
  double sum = 0;
  for (size_t i = 0; i < count; ++i) {
    const int bits = RepresentationLimitBits(
        m, half_extent, width, height, tolerance_px, positions_xyz + 3 * i);
    if (bits == 0) continue;
    ++limit.vertices;
    sum += bits;
  }
  limit.mean_bits = limit.vertices > 0 ? sum / double(limit.vertices) : 0.0;
  return limit;
}

}  // namespace vpsim::analysis
