// Lit static geometry planned like unlit (issue 4): a static buffer's cube and
// octree cover the vertices its draws reference, so normals stored after the
// positions, or interleaved with them, change neither; and with point and
// spot lights the position bits also meet the lighting bound
// (driver/position_lighting_bound.h), view-dependent included.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/lighting_reference.h"
#include "tests/api/api_test_util.h"
#include "vpsim/vp.h"

namespace vpsim::api_test {
namespace {

// A UV sphere of radius 1 at the origin: positions, unit normals, indices.
struct Sphere {
  std::vector<float> p, n;
  std::vector<uint32_t> indices;
};
Sphere MakeSphere(int slices, int stacks) {
  Sphere s;
  for (int i = 0; i <= stacks; ++i) {
    const double theta = M_PI * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2 * M_PI * j / slices;
      const float x = float(std::sin(theta) * std::cos(phi)),
                  y = float(std::cos(theta)),
                  z = float(std::sin(theta) * std::sin(phi));
      s.p.insert(s.p.end(), {x, y, z});
      s.n.insert(s.n.end(), {x, y, z});
    }
  }
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const uint32_t a = uint32_t(i * slices + j),
                     b = uint32_t(i * slices + (j + 1) % slices);
      const uint32_t c = a + uint32_t(slices), d = b + uint32_t(slices);
      s.indices.insert(s.indices.end(), {a, c, b, b, c, d});
    }
  }
  return s;
}
const Sphere& TheSphere() {
  static const Sphere s = MakeSphere(48, 32);
  return s;
}

double Stat(const char* group, const char* name) {
  const VPuint n = vpGetStatCount();
  for (VPuint i = 0; i < n; ++i) {
    VPstatinfo info;
    vpGetStat(i, &info);
    if (std::string(info.group) == group && std::string(info.name) == name)
      return info.value;
  }
  ADD_FAILURE() << "no statistic " << group << "." << name;
  return 0;
}

enum class Layout { kSeparate, kAfterPositions, kInterleaved };

// Uploads the sphere in `layout` and sets the vertex and normal pointers.
void Upload(Layout layout, VPuint buffers[2]) {
  const Sphere& s = TheSphere();
  vpGenBuffers(2, buffers);
  vpBindBuffer(VP_ARRAY_BUFFER, buffers[0]);
  std::vector<float> data;
  const size_t n = s.p.size() / 3;
  if (layout == Layout::kInterleaved) {
    for (size_t v = 0; v < n; ++v) {
      data.insert(data.end(), &s.p[3 * v], &s.p[3 * v] + 3);
      data.insert(data.end(), &s.n[3 * v], &s.n[3 * v] + 3);
    }
  } else {
    data = s.p;
    if (layout == Layout::kAfterPositions)
      data.insert(data.end(), s.n.begin(), s.n.end());
  }
  vpBufferData(VP_ARRAY_BUFFER, VPsizeiptr(data.size() * sizeof(float)),
               data.data(), VP_STATIC_DRAW);
  const VPsizei stride = layout == Layout::kInterleaved ? 24 : 0;
  vpVertexPointer(3, VP_FLOAT, stride, nullptr);
  if (layout == Layout::kSeparate) {
    vpBindBuffer(VP_ARRAY_BUFFER, 0);
    vpNormalPointer(VP_FLOAT, 0, s.n.data());
  } else {
    const size_t offset =
        layout == Layout::kInterleaved ? 12 : s.p.size() * sizeof(float);
    vpNormalPointer(VP_FLOAT, stride, reinterpret_cast<const void*>(offset));
  }
  vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, buffers[1]);
  vpBufferData(VP_ELEMENT_ARRAY_BUFFER,
               VPsizeiptr(s.indices.size() * sizeof(uint32_t)),
               s.indices.data(), VP_STATIC_DRAW);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpEnableClientState(VP_NORMAL_ARRAY);
}

constexpr double kDistance = 3;

void Camera() {
  vpViewport(0, 0, 1024, 1024);
  vpMatrixMode(VP_PROJECTION);
  vpFrustum(-0.5, 0.5, -0.5, 0.5, 1, 100);
  vpMatrixMode(VP_MODELVIEW);
  vpLoadIdentity();
}

// Lights set with an identity modelview (eye space), then the sphere's
// modelview. positional: a point light and a spot near the sphere, else one
// directional light.
LightingState Lights(bool positional) {
  LightingState s;
  s.lighting = true;
  s.normalize = true;
  vpEnable(VP_LIGHTING);
  vpEnable(VP_NORMALIZE);
  const float spec[4] = {0.8f, 0.8f, 0.8f, 1}, shiny = 32;
  vpMaterialfv(VP_FRONT, VP_SPECULAR, spec);
  vpMaterialf(VP_FRONT, VP_SHININESS, shiny);
  s.front.specular = {double(spec[0]), double(spec[1]), double(spec[2]), 1};
  s.front.shininess = shiny;
  struct L {
    float pos[4], dir[3], cutoff, exponent, lin;
  };
  const std::vector<L> lights =
      positional
          ? std::vector<L>{{{1.5f, 1.0f, -1.5f, 1}, {0, 0, -1}, 180, 0, 0.3f},
                           {{-0.5f, 2.0f, -2.0f, 1},
                            {0.1f, -1, -0.3f},
                            35,
                            8,
                            0}}
          : std::vector<L>{{{0.5f, 1.0f, 1.0f, 0}, {0, 0, -1}, 180, 0, 0}};
  for (size_t i = 0; i < lights.size(); ++i) {
    const L& l = lights[i];
    const VPenum id = VP_LIGHT0 + VPenum(i);
    const float white[4] = {0.6f, 0.6f, 0.6f, 1};
    vpEnable(id);
    vpLightfv(id, VP_POSITION, l.pos);
    vpLightfv(id, VP_DIFFUSE, white);
    vpLightfv(id, VP_SPECULAR, white);
    vpLightfv(id, VP_SPOT_DIRECTION, l.dir);
    vpLightf(id, VP_SPOT_CUTOFF, l.cutoff);
    vpLightf(id, VP_SPOT_EXPONENT, l.exponent);
    vpLightf(id, VP_LINEAR_ATTENUATION, l.lin);
    LightSourceState& r = s.lights[i];
    r.enabled = true;
    r.position = {l.pos[0], l.pos[1], l.pos[2], l.pos[3]};
    r.spot_direction = {l.dir[0], l.dir[1], l.dir[2]};
    r.spot_cutoff = l.cutoff;
    r.spot_exponent = l.exponent;
    r.linear_attenuation = l.lin;
    r.diffuse =
        r.specular = {double(white[0]), double(white[1]), double(white[2]), 1};
  }
  vpTranslatef(0, 0, float(-kDistance));
  return s;
}

struct Frame {
  double bits = 0;  // driver.average_bits_per_coordinate
  double view_dependent_draws = 0;
  double lighting_bits = 0;
  double max_lsb = 0;
  int violations = 0;
};

Frame DrawSphere(Layout layout, VPenum mode, bool positional) {
  ContextPtr ctx = MakeCurrentContext();
  Camera();
  const LightingState state = Lights(positional);
  VPuint buffers[2];
  Upload(layout, buffers);
  vpHint(VP_PRECISION_MODE, mode);
  vpDrawElements(VP_TRIANGLES, VPsizei(TheSphere().indices.size()),
                 VP_UNSIGNED_INT, nullptr);
  vpSwapBuffers();
  EXPECT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  Frame f;
  f.bits = Stat("driver", "average_bits_per_coordinate");
  f.view_dependent_draws = Stat("driver", "view_dependent_draws");
  f.lighting_bits = Stat("driver", "lighting_position_bits_max");
  const double white[4] = {1, 1, 1, 1};
  for (const VPoutputvertex& v : ReadAllOutput()) {
    const float* p = &TheSphere().p[3 * v.vertex];
    const float* nn = &TheSphere().n[3 * v.vertex];
    const double eye[3] = {p[0], p[1], p[2] - kDistance},
                 n[3] = {nn[0], nn[1], nn[2]};
    const double got[4] = {v.r, v.g, v.b, v.a};
    const double e = analysis::ColourErrorLsb(state, eye, n, white, got, 8);
    f.max_lsb = std::max(f.max_lsb, e);
    if (e > 1) ++f.violations;
  }
  return f;
}

std::string Name(Layout l) {
  return l == Layout::kSeparate      ? "separate"
         : l == Layout::kInterleaved ? "interleaved"
                                     : "after";
}

// The cube and octree of the referenced vertices: the normals stored after
// the positions, or between them, leave the plan as with positions alone.
TEST(LightingPlan, NormalsInTheBufferDoNotChangeThePlan) {
  for (const VPenum mode : {VP_UNIFORM_FIXED, VP_VIEW_DEPENDENT}) {
    const Frame alone = DrawSphere(Layout::kSeparate, mode, false);
    EXPECT_EQ(alone.lighting_bits, 0);  // directional light, infinite viewer
    EXPECT_EQ(alone.view_dependent_draws, mode == VP_VIEW_DEPENDENT ? 1 : 0);
    for (const Layout layout :
         {Layout::kAfterPositions, Layout::kInterleaved}) {
      const Frame f = DrawSphere(layout, mode, false);
      EXPECT_EQ(f.bits, alone.bits) << Name(layout);
      EXPECT_EQ(f.view_dependent_draws, alone.view_dependent_draws)
          << Name(layout);
      EXPECT_EQ(f.violations, 0) << Name(layout) << " max " << f.max_lsb;
    }
  }
}

// Point and spot lights 1-2 radii from the sphere, shininess 32: the
// screen's bits alone would move L and H by far more than the colour
// allows; with the lighting bound every vertex is within 1 LSB, view
// dependent too, at more bits than the directional light needs.
TEST(LightingPlan, PositionalLightsRaiseThePositionBits) {
  for (const VPenum mode : {VP_UNIFORM_FIXED, VP_VIEW_DEPENDENT}) {
    const Frame directional = DrawSphere(Layout::kAfterPositions, mode, false);
    const Frame f = DrawSphere(Layout::kAfterPositions, mode, true);
    EXPECT_EQ(f.view_dependent_draws, mode == VP_VIEW_DEPENDENT ? 1 : 0);
    EXPECT_GT(f.lighting_bits, 0);
    EXPECT_GT(f.bits, directional.bits);
    EXPECT_LE(f.lighting_bits, 32);
    EXPECT_EQ(f.violations, 0) << "max " << f.max_lsb << " LSB";
    std::printf(
        "[ mode %#x ] bits %.3f (directional %.3f), lighting bits %g, max %.3f "
        "LSB\n",
        unsigned(mode), f.bits, directional.bits, f.lighting_bits, f.max_lsb);
  }
}

// The colour contract at GL's specular switch, end to end: a light along
// +y lights the sphere's equator (normals with y = float(cos(pi/2)) =
// 6e-17) exactly at grazing. GL's N.L > 0 switch is then on in the
// reference and off on the chip (whose normal's y rounds to 0), a jump of
// up to 0.48 x 0.71 = 87 LSB at shininess 1; within LightingBranchMargin
// either side is accepted, so no vertex violates the contract, while the
// strict reference flags the equator.
TEST(LightingPlan, GrazingEquatorTakesEitherSideOfTheSwitch) {
  ContextPtr ctx = MakeCurrentContext();
  Camera();
  vpEnable(VP_LIGHTING);
  vpEnable(VP_LIGHT0);
  const float spec[4] = {0.8f, 0.8f, 0.8f, 1}, light[4] = {0.6f, 0.6f, 0.6f, 1};
  const float up[4] = {0, 1, 0, 0};
  vpMaterialfv(VP_FRONT, VP_SPECULAR, spec);
  vpMaterialf(VP_FRONT, VP_SHININESS, 1);
  vpLightfv(VP_LIGHT0, VP_POSITION, up);
  vpLightfv(VP_LIGHT0, VP_SPECULAR, light);
  LightingState state;
  state.lighting = true;
  state.front.specular = {double(spec[0]), double(spec[1]), double(spec[2]), 1};
  state.front.shininess = 1;
  state.lights[0].enabled = true;
  state.lights[0].position = {0, 1, 0, 0};
  state.lights[0].diffuse = {1, 1, 1, 1};  // GL's light 0 default
  state.lights[0].specular = {double(light[0]), double(light[1]),
                              double(light[2]), 1};
  vpTranslatef(0, 0, float(-kDistance));
  VPuint buffers[2];
  Upload(Layout::kAfterPositions, buffers);
  vpDrawElements(VP_TRIANGLES, VPsizei(TheSphere().indices.size()),
                 VP_UNSIGNED_INT, nullptr);
  vpSwapBuffers();
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  const double white[4] = {1, 1, 1, 1};
  int strict_over = 0, over = 0, near = 0;
  double worst_strict = 0;
  for (const VPoutputvertex& v : ReadAllOutput()) {
    const float* p = &TheSphere().p[3 * v.vertex];
    const float* nn = &TheSphere().n[3 * v.vertex];
    const double eye[3] = {p[0], p[1], p[2] - kDistance},
                 n[3] = {nn[0], nn[1], nn[2]};
    const double got[4] = {v.r, v.g, v.b, v.a};
    double ref[4];
    analysis::LightVertexReference(state, eye, n, white, ref);
    double strict = 0;
    for (int k = 0; k < 4; ++k)
      strict = std::max(strict, std::fabs(got[k] - ref[k]) * 255);
    worst_strict = std::max(worst_strict, strict);
    if (strict > 1) ++strict_over;
    int choices = 1;
    if (analysis::ColourErrorLsb(state, eye, n, white, got, 8, &choices) > 1)
      ++over;
    if (choices > 1) ++near;
  }
  EXPECT_EQ(over, 0);
  EXPECT_GE(near, 48);         // the equator ring, at least
  EXPECT_GT(strict_over, 10);  // the strict reference would flag it
  EXPECT_GT(worst_strict, 50);
}

}  // namespace
}  // namespace vpsim::api_test
