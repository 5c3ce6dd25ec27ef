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

namespace {

// One light's contribution (RGB) under a choice of GL's two switches.
struct Branches {
  int count = 1;         // 1 to 3 distinct choices
  double rgb[3][3] = {};
};

// The material with the colour material applied, the normal as lit, and
// the scene colour (emission + global ambient x material ambient).
struct Prepared {
  MaterialState m;
  double n[3];
  double base[3];
};

Prepared Prepare(const LightingState& s, const double normal[3], const double color[4]) {
  Prepared p;
  p.m = s.front;
  if (s.color_material) {
    std::array<double, 4> c{color[0], color[1], color[2], color[3]};
    switch (s.color_material_mode) {
      case ColorMaterialMode::kEmission: p.m.emission = c; break;
      case ColorMaterialMode::kAmbient: p.m.ambient = c; break;
      case ColorMaterialMode::kDiffuse: p.m.diffuse = c; break;
      case ColorMaterialMode::kSpecular: p.m.specular = c; break;
      case ColorMaterialMode::kAmbientAndDiffuse:
        p.m.ambient = c;
        p.m.diffuse = c;
        break;
    }
  }
  if (s.normalize) {
    Unit(normal, p.n);
  } else {
    for (int i = 0; i < 3; ++i) p.n[i] = normal[i];
  }
  for (int k = 0; k < 3; ++k) {
    p.base[k] = p.m.emission[k] + p.m.ambient[k] * s.global_ambient[k];
  }
  return p;
}

// GL's terms of light l at the vertex. margin < 0: GL's switches as
// specified (one choice). margin >= 0: where the exact N.L (with a specular
// term) or the spot cosine is within margin of its switch, the choices on
// either side.
Branches LightTerms(const LightingState& s, const LightSourceState& l, const Prepared& p,
                    const double eye[3], double margin) {
  const MaterialState& m = p.m;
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
  // Spot: inside the cone (spot_in) or not; both near the edge.
  double spot_in = 1;
  bool in = true, edge = false;
  if (l.spot_cutoff != 180) {
    double dir[3] = {l.spot_direction[0], l.spot_direction[1], l.spot_direction[2]};
    double sd[3];
    Unit(dir, sd);
    const double cos_angle = -Dot(vp, sd);
    const double cos_cutoff = std::cos(l.spot_cutoff * M_PI / 180);
    in = cos_angle >= cos_cutoff;
    edge = margin >= 0 && std::fabs(cos_angle - cos_cutoff) <= margin;
    spot_in = std::pow(std::max(cos_angle, 0.0), l.spot_exponent);
  }
  const double raw_ndotl = Dot(p.n, vp);
  const double ndotl = std::max(raw_ndotl, 0.0);
  // Specular with GL's switch taken as on, whatever N.L.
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
  const double spec_on = zero_h ? 0.0 : std::pow(std::max(Dot(p.n, uh), 0.0), m.shininess);
  const bool front = raw_ndotl > 0;
  const bool has_specular =
      m.specular[0] * l.specular[0] != 0 || m.specular[1] * l.specular[1] != 0 ||
      m.specular[2] * l.specular[2] != 0;
  const bool grazing = margin >= 0 && has_specular && std::fabs(raw_ndotl) <= margin;

  Branches b;
  b.count = 0;
  auto add = [&](double spot, double spec) {
    for (int k = 0; k < 3; ++k) {
      b.rgb[b.count][k] = att * spot *
                          (m.ambient[k] * l.ambient[k] + ndotl * m.diffuse[k] * l.diffuse[k] +
                           spec * m.specular[k] * l.specular[k]);
    }
    ++b.count;
  };
  if (in || edge) {
    add(spot_in, front ? spec_on : 0.0);
    if (grazing) add(spot_in, front ? 0.0 : spec_on);
  }
  if (!in || edge) add(0.0, 0.0);
  return b;
}

}  // namespace

void LightVertexReference(const LightingState& s, const double eye[3],
                          const double normal[3], const double color[4],
                          double out[4]) {
  if (!s.lighting) {
    for (int i = 0; i < 4; ++i) out[i] = std::clamp(color[i], 0.0, 1.0);
    return;
  }
  const Prepared p = Prepare(s, normal, color);
  double c[3] = {p.base[0], p.base[1], p.base[2]};
  for (const LightSourceState& l : s.lights) {
    if (!l.enabled) continue;
    const Branches b = LightTerms(s, l, p, eye, -1);
    for (int k = 0; k < 3; ++k) c[k] += b.rgb[0][k];
  }
  for (int k = 0; k < 3; ++k) out[k] = std::clamp(c[k], 0.0, 1.0);
  out[3] = std::clamp(p.m.diffuse[3], 0.0, 1.0);
}

double ColourErrorLsb(const LightingState& s, const double eye[3], const double normal[3],
                      const double color[4], const double chip[4], int colour_bits,
                      int* choices) {
  const double levels = std::ldexp(1.0, colour_bits) - 1;
  if (choices != nullptr) *choices = 1;
  if (!s.lighting) {
    double worst = 0;
    for (int k = 0; k < 4; ++k) {
      worst = std::max(worst, std::fabs(chip[k] - std::clamp(color[k], 0.0, 1.0)) * levels);
    }
    return worst;
  }
  const Prepared p = Prepare(s, normal, color);
  const double margin = LightingBranchMargin(colour_bits);
  Branches lights[kMaxLights];
  int n = 0, combinations = 1;
  for (const LightSourceState& l : s.lights) {
    if (!l.enabled) continue;
    lights[n] = LightTerms(s, l, p, eye, margin);
    combinations *= lights[n].count;
    ++n;
  }
  if (choices != nullptr) *choices = combinations;
  const double alpha_error = std::fabs(chip[3] - std::clamp(p.m.diffuse[3], 0.0, 1.0)) * levels;
  // Every combination of the lights' choices (at most 3^8; almost always 1).
  double best = INFINITY;
  for (int code = 0; code < combinations; ++code) {
    double c[3] = {p.base[0], p.base[1], p.base[2]};
    int rest = code;
    for (int i = 0; i < n; ++i) {
      const int choice = rest % lights[i].count;
      rest /= lights[i].count;
      for (int k = 0; k < 3; ++k) c[k] += lights[i].rgb[choice][k];
    }
    double worst = alpha_error;
    for (int k = 0; k < 3; ++k) {
      worst = std::max(worst, std::fabs(chip[k] - std::clamp(c[k], 0.0, 1.0)) * levels);
    }
    best = std::min(best, worst);
  }
  return best;
}

}  // namespace vpsim::analysis
