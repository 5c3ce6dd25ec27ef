#include "driver/position_lighting_bound.h"

#include <algorithm>
#include <cmath>

#include "core/lighting_state.h"

namespace vpsim {
namespace {

double Length(const double v[3]) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

double MaxOf(const double v[3]) { return std::max({v[0], v[1], v[2]}); }

// max over the sign choices of |M (s0 a, s1 b, s2 c)| (M column-major 4x4,
// its upper 3x3): the farthest corner of the box of half sizes (a, b, c)
// through M. The four choices with s2 = +1 cover all (the others negate).
double CornerRadius(const double m[16], double a, double b, double c) {
  double r = 0;
  for (int s0 = -1; s0 <= 1; s0 += 2) {
    for (int s1 = -1; s1 <= 1; s1 += 2) {
      double v[3];
      for (int row = 0; row < 3; ++row) {
        v[row] = m[row] * s0 * a + m[4 + row] * s1 * b + m[8 + row] * c;
      }
      r = std::max(r, Length(v));
    }
  }
  return r;
}

}  // namespace

PositionLightingBound::PositionLightingBound(const ChipLightingSetup& setup) {
  std::copy(setup.eye_from_vertex, setup.eye_from_vertex + 16, m_);
  if (!setup.enabled) return;
  local_viewer_ = setup.local_viewer;
  active_ = local_viewer_;
  const double s = setup.shininess > 0 ? std::max(1.0, setup.shininess) : 0.0;
  for (const ChipLight& l : setup.lights) {
    Light light;
    light.positional = l.position[3] != 0;
    active_ |= light.positional;
    for (int k = 0; k < 3; ++k)
      light.p[k] = light.positional ? l.position[k] / l.position[3] : 0;
    light.kc = l.attenuation[0];
    light.kl = l.attenuation[1];
    light.kq = l.attenuation[2];
    const double amb = MaxOf(l.ambient), dif = MaxOf(l.diffuse),
                 spe = MaxOf(l.specular);
    const double products =
        std::max(0.0, amb) + std::max(0.0, dif) + std::max(0.0, spe);
    const bool spot = l.spot_cutoff != 180;
    const double spot_exponent = spot ? std::max(1.0, l.spot_exponent) : 0.0;
    const bool attenuated = light.kl != 0 || light.kq != 0;
    light.weight_h = 8 * s * std::max(0.0, spe);
    if (light.positional) {
      light.weight_x =
          (3.0 * (attenuated ? 1 : 0) + 2 * spot_exponent) * products +
          2 * std::max(0.0, dif);
      light.switches = spe > 0 || spot;
    }
    lights_.push_back(light);
  }
  error_per_lsb_ = 0.5 * CornerRadius(m_, 1, 1, 1);
  colour_budget_ = std::ldexp(1.0, -(setup.colour_bits + 2));
  branch_margin_ = LightingBranchMargin(setup.colour_bits);
}

double PositionLightingBound::AllowedError(const NormalizedBox& box,
                                           bool farthest) const {
  double c[3], e[3];
  for (int a = 0; a < 3; ++a) c[a] = 0.5 * (box.lo[a] + box.hi[a]);
  for (int row = 0; row < 3; ++row) {
    e[row] =
        m_[12 + row] + m_[row] * c[0] + m_[4 + row] * c[1] + m_[8 + row] * c[2];
  }
  const double r = CornerRadius(m_, 0.5 * (box.hi[0] - box.lo[0]),
                                0.5 * (box.hi[1] - box.lo[1]),
                                0.5 * (box.hi[2] - box.lo[2]));
  const auto distance = [&](double centre_distance) {
    return farthest ? centre_distance + r : std::max(0.0, centre_distance - r);
  };
  double allowed = INFINITY;
  double y_weight = 0;  // sum of the factors of y = eps / d_e
  const double d_eye = distance(Length(e));
  double g = 0;  // colour error per unit of eps
  for (const Light& l : lights_) {
    double a = 1, inv_d = 0;
    if (l.positional) {
      const double v[3] = {l.p[0] - e[0], l.p[1] - e[1], l.p[2] - e[2]};
      const double d = distance(Length(v));
      const double denominator = l.kc + l.kl * d + l.kq * d * d;
      if (!(d > 0) || !(denominator > 0)) return 0;  // at the light: unbounded
      a = 1 / denominator;
      inv_d = 1 / d;
      allowed = std::min(allowed, d / 8);
      // The switches' share of the branch margin: 1.5 * 2x <= margin / 2.
      if (l.switches) allowed = std::min(allowed, branch_margin_ * d / 6);
    }
    g += 1.5 * a * (l.weight_x * inv_d + l.weight_h * inv_d);
    if (local_viewer_) y_weight += 1.5 * a * l.weight_h;
  }
  if (local_viewer_) {
    if (!(d_eye > 0)) return 0;
    allowed = std::min(allowed, d_eye / 8);
    g += y_weight / d_eye;
  }
  if (g > 0) allowed = std::min(allowed, colour_budget_ / g);
  return allowed;
}

double PositionLightingBound::AllowedError(const double u[3]) const {
  NormalizedBox point;
  for (int a = 0; a < 3; ++a) point.lo[a] = point.hi[a] = u[a];
  return AllowedError(point, false);
}

int PositionLightingBound::BitsForError(double allowed) const {
  if (!active_) return 0;
  for (int b = 2; b <= 32; ++b) {
    if (error_per_lsb_ / (std::ldexp(1.0, b - 1) - 1) <= allowed) return b;
  }
  return 33;
}

int PositionLightingBound::Bits(const NormalizedBox& box) const {
  return active_ ? BitsForError(AllowedError(box, false)) : 0;
}

int PositionLightingBound::BitsAtFarthest(const NormalizedBox& box) const {
  return active_ ? BitsForError(AllowedError(box, true)) : 0;
}

}  // namespace vpsim
