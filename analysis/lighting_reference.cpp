#include "analysis/lighting_reference.h"

#include <algorithm>
#include <cmath>

namespace vpsim::analysis {
namespace {

double Dot(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// a / |a|, or zero for a zero vector (the defined case of the header).
void Unit(const double a[3], double out[3]) {
  const double len = std::sqrt(Dot(a, a));
  for (int i = 0; i < 3; ++i) out[i] = len > 0 ? a[i] / len : 0.0;
}

}  // namespace

void ReferenceNormalMatrix(const double m[16], bool rescale_normal,
                           double n[9]) {
  // Upper 3x3, a[row][col] = m[col * 4 + row].
  double a[3][3];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) a[r][c] = m[c * 4 + r];
  }
  const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                     a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                     a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  // inv = adj / det; the normal matrix is inv^T, i.e. cofactor / det.
  double inv[3][3];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      const int r1 = (c + 1) % 3, r2 = (c + 2) % 3;
      const int c1 = (r + 1) % 3, c2 = (r + 2) % 3;
      inv[r][c] = (a[r1][c1] * a[r2][c2] - a[r1][c2] * a[r2][c1]) / det;
    }
  }
  double scale = 1;
  if (rescale_normal) {
    // GL: f = 1 / sqrt(m33^2... ) of the inverse's third row.
    const double len = std::sqrt(inv[2][0] * inv[2][0] + inv[2][1] * inv[2][1] +
                                 inv[2][2] * inv[2][2]);
    scale = len > 0 ? 1 / len : 1;
  }
  // n_eye = n_obj^T inv: n_eye[c] = sum_r n_obj[r] inv[r][c]; as a
  // column-major matrix N with n_eye = N n_obj, N[row c][col r] = inv[r][c].
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) n[r * 3 + c] = inv[r][c] * scale;
  }
}

void LightVertexReference(const LightingState& s, const double eye[3],
                          const double normal[3], const double color[4],
                          double out[4]) {
  if (!s.lighting) {
    for (int i = 0; i < 4; ++i) out[i] = std::clamp(color[i], 0.0, 1.0);
    return;
  }
  MaterialState m = s.front;
  if (s.color_material) {
    std::array<double, 4> c{color[0], color[1], color[2], color[3]};
    switch (s.color_material_mode) {
      case ColorMaterialMode::kEmission: m.emission = c; break;
      case ColorMaterialMode::kAmbient: m.ambient = c; break;
      case ColorMaterialMode::kDiffuse: m.diffuse = c; break;
      case ColorMaterialMode::kSpecular: m.specular = c; break;
      case ColorMaterialMode::kAmbientAndDiffuse:
        m.ambient = c;
        m.diffuse = c;
        break;
    }
  }
  double n[3];
  if (s.normalize) {
    Unit(normal, n);
  } else {
    for (int i = 0; i < 3; ++i) n[i] = normal[i];
  }
  double c[3];
  for (int k = 0; k < 3; ++k) {
    c[k] = m.emission[k] + m.ambient[k] * s.global_ambient[k];
  }
  for (const LightSourceState& l : s.lights) {
    if (!l.enabled) continue;
    double vp[3];
    double att = 1;
    if (l.position[3] != 0) {
      double d[3];
      for (int i = 0; i < 3; ++i) d[i] = l.position[i] / l.position[3] - eye[i];
      const double dist = std::sqrt(Dot(d, d));
      att = 1 / (l.constant_attenuation + l.linear_attenuation * dist +
                 l.quadratic_attenuation * dist * dist);
      Unit(d, vp);
    } else {
      double d[3] = {l.position[0], l.position[1], l.position[2]};
      Unit(d, vp);
    }
    double spot = 1;
    if (l.spot_cutoff != 180) {
      double dir[3] = {l.spot_direction[0], l.spot_direction[1],
                       l.spot_direction[2]};
      double sd[3];
      Unit(dir, sd);
      const double cos_angle = -Dot(vp, sd);
      spot = cos_angle < std::cos(l.spot_cutoff * M_PI / 180)
                 ? 0.0
                 : std::pow(std::max(cos_angle, 0.0), l.spot_exponent);
    }
    const double ndotl = std::max(Dot(n, vp), 0.0);
    double spec = 0;
    if (ndotl > 0) {
      double h[3];
      if (s.local_viewer) {
        double e[3] = {-eye[0], -eye[1], -eye[2]};
        double ue[3];
        Unit(e, ue);
        for (int i = 0; i < 3; ++i) h[i] = vp[i] + ue[i];
      } else {
        h[0] = vp[0];
        h[1] = vp[1];
        h[2] = vp[2] + 1;
      }
      double uh[3];
      Unit(h, uh);
      const bool zero_h = Dot(h, h) == 0;
      spec = zero_h ? 0.0 : std::pow(std::max(Dot(n, uh), 0.0), m.shininess);
    }
    for (int k = 0; k < 3; ++k) {
      c[k] += att * spot *
              (m.ambient[k] * l.ambient[k] + ndotl * m.diffuse[k] * l.diffuse[k] +
               spec * m.specular[k] * l.specular[k]);
    }
  }
  for (int k = 0; k < 3; ++k) out[k] = std::clamp(c[k], 0.0, 1.0);
  out[3] = std::clamp(m.diffuse[3], 0.0, 1.0);
}

}  // namespace vpsim::analysis
