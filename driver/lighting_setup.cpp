#include "driver/lighting_setup.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace vpsim {
namespace {

// Inverse transpose of the upper 3x3 by cofactors: N = cof(A) / det(A).
void NormalMatrix(const double m[16], bool rescale, double out[9]) {
  auto a = [&](int r, int c) { return m[c * 4 + r]; };
  double cof[3][3];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
      cof[r][c] = a(r1, c1) * a(r2, c2) - a(r1, c2) * a(r2, c1);
    }
  }
  const double det = a(0, 0) * cof[0][0] + a(0, 1) * cof[0][1] + a(0, 2) * cof[0][2];
  double scale = 1 / det;
  if (rescale) {
    // GL: the inverse's third row is cof[r][2] / det over r; its length.
    const double len = std::sqrt(cof[0][2] * cof[0][2] + cof[1][2] * cof[1][2] +
                                 cof[2][2] * cof[2][2]) / std::fabs(det);
    if (len > 0) scale /= len;
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[c * 3 + r] = cof[r][c] * scale;
  }
}

}  // namespace

void BuildChipLightingSetup(const LightingState& s, const double modelview[16],
                            const double eye_from_vertex[16], const BoundingCube* cube,
                            int colour_bits, ChipLightingSetup* out) {
  ChipLightingSetup& c = *out;
  c = ChipLightingSetup();
  c.enabled = s.lighting;
  c.colour_bits = colour_bits;
  // Off, the setup does not depend on the matrices: it is not re-sent when
  // they change.
  if (!s.lighting) return;
  std::memcpy(c.eye_from_vertex, eye_from_vertex, sizeof c.eye_from_vertex);
  c.local_viewer = s.local_viewer;
  c.normalize = s.normalize;
  NormalMatrix(modelview, s.rescale_normal && !s.normalize, c.normal_matrix);
  const MaterialState& m = s.front;
  bool cm_emission = false, cm_ambient = false, cm_diffuse = false, cm_specular = false;
  if (s.color_material) {
    switch (s.color_material_mode) {
      case ColorMaterialMode::kEmission: cm_emission = true; break;
      case ColorMaterialMode::kAmbient: cm_ambient = true; break;
      case ColorMaterialMode::kDiffuse: cm_diffuse = true; break;
      case ColorMaterialMode::kSpecular: cm_specular = true; break;
      case ColorMaterialMode::kAmbientAndDiffuse: cm_ambient = cm_diffuse = true; break;
    }
  }
  c.color_material = (cm_emission ? kColorMaterialEmission : 0) |
                     (cm_ambient ? kColorMaterialAmbient : 0) |
                     (cm_diffuse ? kColorMaterialDiffuse : 0) |
                     (cm_specular ? kColorMaterialSpecular : 0);
  for (int k = 0; k < 3; ++k) {
    // scene = emission + global ambient x ambient, with the colour in place
    // of whichever of the two the colour material replaces.
    c.scene_base[k] = (cm_emission ? 0 : m.emission[k]) +
                      (cm_ambient ? 0 : s.global_ambient[k] * m.ambient[k]);
    c.scene_factor[k] = (cm_emission ? 1 : 0) + (cm_ambient ? s.global_ambient[k] : 0);
  }
  c.alpha = m.diffuse[3];
  c.alpha_from_color = cm_diffuse;
  c.shininess = m.shininess;
  // The geometry's bounding sphere in eye space, for attenuation bounds.
  double centre[3] = {0, 0, 0}, radius = 0;
  if (cube != nullptr) {
    double frobenius = 0;
    for (int col = 0; col < 3; ++col) {
      for (int row = 0; row < 3; ++row) frobenius += modelview[col * 4 + row] * modelview[col * 4 + row];
    }
    for (int row = 0; row < 3; ++row) {
      centre[row] = modelview[12 + row];
      for (int col = 0; col < 3; ++col) centre[row] += modelview[col * 4 + row] * cube->center[col];
    }
    radius = std::sqrt(frobenius) * cube->half_extent * std::sqrt(3.0);
  }
  for (const LightSourceState& l : s.lights) {
    if (!l.enabled) continue;
    ChipLight cl;
    for (int k = 0; k < 4; ++k) cl.position[k] = l.position[k];
    const double dl = std::sqrt(l.spot_direction[0] * l.spot_direction[0] +
                                l.spot_direction[1] * l.spot_direction[1] +
                                l.spot_direction[2] * l.spot_direction[2]);
    for (int k = 0; k < 3; ++k) cl.spot_direction[k] = dl > 0 ? l.spot_direction[k] / dl : 0;
    cl.spot_exponent = l.spot_exponent;
    cl.spot_cutoff = l.spot_cutoff;
    cl.attenuation[0] = l.constant_attenuation;
    cl.attenuation[1] = l.linear_attenuation;
    cl.attenuation[2] = l.quadratic_attenuation;
    for (int k = 0; k < 3; ++k) {
      cl.ambient[k] = l.ambient[k] * (cm_ambient ? 1 : m.ambient[k]);
      cl.diffuse[k] = l.diffuse[k] * (cm_diffuse ? 1 : m.diffuse[k]);
      cl.specular[k] = l.specular[k] * (cm_specular ? 1 : m.specular[k]);
    }
    if (l.position[3] == 0) {
      cl.attenuation_bound = 1;
    } else {
      double dmin = 0;
      if (cube != nullptr) {
        double d2 = 0;
        for (int k = 0; k < 3; ++k) {
          const double d = l.position[k] / l.position[3] - centre[k];
          d2 += d * d;
        }
        dmin = std::max(0.0, std::sqrt(d2) - radius);
      }
      const double denominator = l.constant_attenuation + l.linear_attenuation * dmin +
                                 l.quadratic_attenuation * dmin * dmin;
      cl.attenuation_bound = denominator > 0 ? 1 / denominator : 0;
    }
    c.lights.push_back(cl);
  }
}

}  // namespace vpsim
