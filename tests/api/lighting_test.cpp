// Lighting through the driver API (vp.h, paper §6): GL's errors for every
// lighting call with the no-state-change check, the colour guarantee end to
// end against the double reference, the defined cases (zero-length and
// non-unit normals, with and without VP_NORMALIZE), colour bits, light
// positions transformed at the call, and work skipped.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "analysis/lighting_reference.h"
#include "tests/api/api_test_util.h"
#include "vpsim/vp.h"

namespace vpsim::api_test {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A small lit patch: 4 triangles in front of the camera, with normals and
// colours in client arrays.
struct Patch {
  std::vector<float> p, n, c;
};
Patch MakePatch() {
  Patch m;
  const float xy[6][2] = {{-0.5f, -0.5f}, {0.5f, -0.5f}, {0.0f, 0.5f},
                          {-0.7f, 0.2f},  {0.7f, 0.1f},  {0.1f, -0.8f}};
  for (int t = 0; t < 4; ++t) {
    for (int k = 0; k < 3; ++k) {
      const float* v = xy[(t + k) % 6];
      m.p.insert(m.p.end(), {v[0], v[1], 0.1f * float(t)});
      const float nx = 0.3f * v[0], ny = 0.2f * v[1], nz = 1;
      const float len = std::sqrt(nx * nx + ny * ny + nz * nz);
      m.n.insert(m.n.end(), {nx / len, ny / len, nz / len});
      m.c.insert(m.c.end(), {0.2f + 0.1f * float(k), 0.5f, 0.9f - 0.2f * float(t), 1});
    }
  }
  return m;
}
const Patch& ThePatch() {
  static const Patch p = MakePatch();
  return p;
}

void Camera() {
  vpMatrixMode(VP_PROJECTION);
  vpFrustum(-1, 1, -1, 1, 1, 10);
  vpMatrixMode(VP_MODELVIEW);
  vpTranslatef(0, 0, -3);
  vpViewport(0, 0, 256, 256);
}

// Every light given distinct non-default values (so a call that changes any
// of them is seen), lighting on with lights 0-2.
void LitState() {
  Camera();
  for (int i = 0; i < VP_MAX_LIGHTS_COUNT; ++i) {
    const VPenum l = VP_LIGHT0 + VPenum(i);
    const float f = 0.1f * float(i);
    const float pos[4] = {f - 0.4f, 1 - f, 2, i % 2 == 0 ? 1.0f : 0.0f};
    const float col[4] = {0.3f + f / 2, 0.4f, 0.5f - f / 2, 1};
    const float dir[3] = {0, -0.2f, -1};
    vpLightfv(l, VP_POSITION, pos);
    vpLightfv(l, VP_DIFFUSE, col);
    vpLightfv(l, VP_SPECULAR, col);
    vpLightfv(l, VP_AMBIENT, col);
    vpLightfv(l, VP_SPOT_DIRECTION, dir);
    vpLightf(l, VP_SPOT_CUTOFF, 60 + float(i));
    vpLightf(l, VP_SPOT_EXPONENT, 2 + float(i));
    vpLightf(l, VP_CONSTANT_ATTENUATION, 1 + f);
    vpLightf(l, VP_LINEAR_ATTENUATION, f);
    vpLightf(l, VP_QUADRATIC_ATTENUATION, f / 2);
  }
  const float spec[4] = {0.5f, 0.5f, 0.4f, 1}, amb[4] = {0.05f, 0.1f, 0.1f, 1};
  vpMaterialfv(VP_FRONT_AND_BACK, VP_SPECULAR, spec);
  vpMaterialf(VP_FRONT, VP_SHININESS, 20);
  vpLightModelfv(VP_LIGHT_MODEL_AMBIENT, amb);
  vpEnable(VP_LIGHTING);
  for (int i = 0; i < 3; ++i) vpEnable(VP_LIGHT0 + VPenum(i));
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpEnableClientState(VP_NORMAL_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, ThePatch().p.data());
  vpNormalPointer(VP_FLOAT, 0, ThePatch().n.data());
  vpColorPointer(4, VP_FLOAT, 0, ThePatch().c.data());
}

const VPenum kCaps[] = {VP_LIGHTING, VP_NORMALIZE, VP_RESCALE_NORMAL, VP_COLOR_MATERIAL,
                        VP_LIGHT0,   VP_LIGHT1,    VP_LIGHT2,         VP_LIGHT3,
                        VP_LIGHT4,   VP_LIGHT5,    VP_LIGHT6,         VP_LIGHT7};

struct Probed {
  std::vector<VPboolean> enabled;
  VPint shade = 0, colour_bits = 0;
  std::vector<std::array<double, 4>> colours;  // per light alone, then together
  VPenum error = VP_NO_ERROR;
};

// Queries, then draws with each light alone (all 8 in turn: every light's
// parameters show), then with colour material, in both precisions.
Probed Probe() {
  Probed r;
  for (VPenum cap : kCaps) r.enabled.push_back(vpIsEnabled(cap));
  vpGetIntegerv(VP_SHADE_MODEL, &r.shade);
  vpGetIntegerv(VP_COLOR_BITS, &r.colour_bits);
  const VPsizei n = VPsizei(ThePatch().p.size() / 3);
  for (VPenum mode : {VP_UNIFORM_FIXED, VP_FLOAT32}) {
    vpHint(VP_PRECISION_MODE, mode);
    for (int pass = 0; pass <= VP_MAX_LIGHTS_COUNT + 1; ++pass) {
      for (int i = 0; i < VP_MAX_LIGHTS_COUNT; ++i) {
        const bool on = pass == i || pass == VP_MAX_LIGHTS_COUNT + 1;
        (on ? vpEnable : vpDisable)(VP_LIGHT0 + VPenum(i));
      }
      if (pass == VP_MAX_LIGHTS_COUNT + 1) {
        vpEnable(VP_COLOR_MATERIAL);
        vpEnableClientState(VP_COLOR_ARRAY);
      }
      vpDrawArrays(VP_TRIANGLES, 0, n);
      vpSwapBuffers();
      for (const VPoutputvertex& v : ReadAllOutput()) r.colours.push_back({v.r, v.g, v.b, v.a});
    }
  }
  r.error = vpGetError();
  return r;
}

struct BadCall {
  const char* name;
  std::function<void()> call;
  VPenum code;
  const char* function;
  const char* argument;
};

const BadCall kBadCalls[] = {
    {"Enable_Cap", [] { vpEnable(0x0B71); }, VP_INVALID_ENUM, "vpEnable", "cap 0x0B71"},
    {"Disable_Cap", [] { vpDisable(0x4008); }, VP_INVALID_ENUM, "vpDisable", "cap 0x4008"},
    {"IsEnabled_Cap", [] { vpIsEnabled(0x1234); }, VP_INVALID_ENUM, "vpIsEnabled", "cap 0x1234"},
    {"Light_Light8", [] { vpLightf(VP_LIGHT0 + 8, VP_SPOT_EXPONENT, 1); }, VP_INVALID_ENUM,
     "vpLightf", "light 0x4008"},
    {"Lightf_Pname", [] { vpLightf(VP_LIGHT1, 0x1600, 1); }, VP_INVALID_ENUM, "vpLightf",
     "pname 0x1600"},
    {"Lightf_VectorPname", [] { vpLightf(VP_LIGHT1, VP_POSITION, 1); }, VP_INVALID_ENUM,
     "vpLightf", "vector form"},
    {"Light_SpotExponentHigh", [] { vpLightf(VP_LIGHT1, VP_SPOT_EXPONENT, 128.5f); },
     VP_INVALID_VALUE, "vpLightf", "VP_SPOT_EXPONENT 128.5"},
    {"Light_SpotExponentNegative", [] { vpLighti(VP_LIGHT2, VP_SPOT_EXPONENT, -1); },
     VP_INVALID_VALUE, "vpLighti", "VP_SPOT_EXPONENT -1"},
    {"Light_Cutoff91", [] { vpLightf(VP_LIGHT3, VP_SPOT_CUTOFF, 91); }, VP_INVALID_VALUE,
     "vpLightf", "VP_SPOT_CUTOFF 91"},
    {"Light_Cutoff179", [] { vpLightf(VP_LIGHT3, VP_SPOT_CUTOFF, 179); }, VP_INVALID_VALUE,
     "vpLightf", "VP_SPOT_CUTOFF 179"},
    {"Light_CutoffNegative", [] {
       const float v = -1;
       vpLightfv(VP_LIGHT4, VP_SPOT_CUTOFF, &v);
     }, VP_INVALID_VALUE, "vpLightfv", "VP_SPOT_CUTOFF -1"},
    {"Light_AttenuationNegative", [] { vpLightf(VP_LIGHT5, VP_LINEAR_ATTENUATION, -0.5f); },
     VP_INVALID_VALUE, "vpLightf", "attenuation 0x1208 -0.5"},
    {"Light_NaNPosition", [] {
       const float p[4] = {0, kNaN, 0, 1};
       vpLightfv(VP_LIGHT6, VP_POSITION, p);
     }, VP_INVALID_VALUE, "vpLightfv", "value 1 is not finite"},
    {"Light_NullParams", [] { vpLightfv(VP_LIGHT6, VP_DIFFUSE, nullptr); }, VP_INVALID_VALUE,
     "vpLightfv", "params is null"},
    {"LightModel_Pname", [] { vpLightModelf(0x0B54, 1); }, VP_INVALID_ENUM, "vpLightModelf",
     "pname 0x0B54"},
    {"LightModel_AmbientScalar", [] { vpLightModeli(VP_LIGHT_MODEL_AMBIENT, 1); },
     VP_INVALID_ENUM, "vpLightModeli", "vector form"},
    {"LightModel_TwoSide", [] { vpLightModeli(VP_LIGHT_MODEL_TWO_SIDE, 1); }, VP_INVALID_VALUE,
     "vpLightModeli", "two-sided lighting is not modelled"},
    {"LightModel_NaNAmbient", [] {
       const float a[4] = {0, 0, kNaN, 1};
       vpLightModelfv(VP_LIGHT_MODEL_AMBIENT, a);
     }, VP_INVALID_VALUE, "vpLightModelfv", "value 2 is not finite"},
    {"Material_Face", [] { vpMaterialf(0x0406, VP_SHININESS, 1); }, VP_INVALID_ENUM,
     "vpMaterialf", "face 0x0406"},
    {"Material_Pname", [] { vpMaterialf(VP_FRONT, VP_POSITION, 1); }, VP_INVALID_ENUM,
     "vpMaterialf", "pname 0x1203"},
    {"Material_VectorPname", [] { vpMaterialf(VP_FRONT, VP_DIFFUSE, 1); }, VP_INVALID_ENUM,
     "vpMaterialf", "vector form"},
    {"Material_Shininess129", [] { vpMaterialf(VP_FRONT_AND_BACK, VP_SHININESS, 129); },
     VP_INVALID_VALUE, "vpMaterialf", "VP_SHININESS 129"},
    {"Material_ShininessNegative", [] {
       const float s = -0.5f;
       vpMaterialfv(VP_FRONT, VP_SHININESS, &s);
     }, VP_INVALID_VALUE, "vpMaterialfv", "VP_SHININESS -0.5"},
    {"ColorMaterial_Face", [] { vpColorMaterial(0x0406, VP_DIFFUSE); }, VP_INVALID_ENUM,
     "vpColorMaterial", "face 0x0406"},
    {"ColorMaterial_Mode", [] { vpColorMaterial(VP_FRONT, VP_SHININESS); }, VP_INVALID_ENUM,
     "vpColorMaterial", "mode 0x1601"},
    {"ShadeModel_Mode", [] { vpShadeModel(0x1D02); }, VP_INVALID_ENUM, "vpShadeModel",
     "mode 0x1D02"},
    {"Normal_NaN", [] { vpNormal3f(0, kNaN, 1); }, VP_INVALID_VALUE, "vpNormal3f", "not finite"},
    {"Color_OutOfRange", [] { vpColor4f(0, 1.5f, 0, 1); }, VP_INVALID_VALUE, "vpColor4f",
     "component 1 1.5"},
    {"NormalPointer_Type", [] { vpNormalPointer(VP_UNSIGNED_SHORT, 0, nullptr); },
     VP_INVALID_ENUM, "vpNormalPointer", "type 0x1403"},
    {"NormalPointer_Stride", [] { vpNormalPointer(VP_FLOAT, 8, nullptr); }, VP_INVALID_VALUE,
     "vpNormalPointer", "stride 8"},
    {"ColorPointer_Size", [] { vpColorPointer(2, VP_FLOAT, 0, nullptr); }, VP_INVALID_VALUE,
     "vpColorPointer", "size 2"},
    {"ColorBits_17", [] { vpPrecisioni(VP_COLOR_BITS, 17); }, VP_INVALID_VALUE, "vpPrecisioni",
     "VP_COLOR_BITS 17"},
    {"ColorBits_Fraction", [] { vpPrecisionf(VP_COLOR_BITS, 7.5f); }, VP_INVALID_VALUE,
     "vpPrecisionf", "VP_COLOR_BITS 7.5"},
};

class LightingErrorTest : public testing::TestWithParam<BadCall> {};

TEST_P(LightingErrorTest, GlErrorNamedAndChangesNothing) {
  const BadCall& c = GetParam();
  ContextPtr with_error = MakeCurrentContext();
  LitState();
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  c.call();
  const std::string message = vpGetErrorMessage();
  EXPECT_NE(message.find(c.function), std::string::npos) << message;
  EXPECT_NE(message.find(c.argument), std::string::npos) << message << " / " << c.argument;
  EXPECT_EQ(vpGetError(), c.code);
  EXPECT_EQ(vpGetError(), VP_NO_ERROR);
  const Probed probed = Probe();

  ContextPtr twin = MakeCurrentContext();
  LitState();
  const Probed expected = Probe();
  EXPECT_EQ(probed.error, VP_NO_ERROR);
  EXPECT_EQ(probed.enabled, expected.enabled);
  EXPECT_EQ(probed.shade, expected.shade);
  EXPECT_EQ(probed.colour_bits, expected.colour_bits);
  ASSERT_EQ(probed.colours.size(), expected.colours.size());
  for (size_t i = 0; i < probed.colours.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      ASSERT_TRUE(SameBits(probed.colours[i][k], expected.colours[i][k]))
          << "colour " << i << " channel " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Lighting, LightingErrorTest, testing::ValuesIn(kBadCalls),
                         [](const testing::TestParamInfo<BadCall>& p) {
                           return std::string(p.param.name);
                         });

// The probe sees each light: a valid change to any of them shows.
TEST(LightingProbe, SeesAValidChangeToAnyLight) {
  ContextPtr a = MakeCurrentContext();
  LitState();
  const Probed base = Probe();
  for (int i = 0; i < VP_MAX_LIGHTS_COUNT; ++i) {
    ContextPtr b = MakeCurrentContext();
    LitState();
    const float red[4] = {0.9f, 0.1f, 0.1f, 1};
    vpLightfv(VP_LIGHT0 + VPenum(i), VP_DIFFUSE, red);
    const Probed changed = Probe();
    EXPECT_NE(changed.colours, base.colours) << "light " << i;
  }
}

// ------------------------------------------------- end to end vs reference --

// The colour guarantee through the whole stack: positions sent at 24 bits
// (VP_VERTEX_BITS) so that the lit position differs from the client's by
// < 2^-23 of the object (a light-vector change far below 1 colour LSB even
// through a power of 128), every channel within 1 LSB of the reference.
TEST(LightingEndToEnd, FixedPointWithinOneLsbOfTheReference) {
  ContextPtr ctx = MakeCurrentContext();
  LitState();
  vpPrecisioni(VP_VERTEX_BITS, 24);
  for (int i = 0; i < VP_MAX_LIGHTS_COUNT; ++i) vpEnable(VP_LIGHT0 + VPenum(i));
  vpEnable(VP_NORMALIZE);
  vpMaterialf(VP_FRONT, VP_SHININESS, 128);
  vpLightModeli(VP_LIGHT_MODEL_LOCAL_VIEWER, 1);
  const VPsizei n = VPsizei(ThePatch().p.size() / 3);
  vpDrawArrays(VP_TRIANGLES, 0, n);
  vpSwapBuffers();
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  const std::vector<VPoutputvertex> out = ReadAllOutput();
  ASSERT_EQ(out.size(), size_t(n));

  // The same state, as the reference takes it (eye-space lights).
  LightingState s;
  s.lighting = true;
  s.normalize = true;
  s.local_viewer = true;
  s.global_ambient = {0.05, 0.1, 0.1, 1};
  s.front.specular = {0.5, 0.5, 0.4, 1};
  s.front.shininess = 128;
  for (int i = 0; i < VP_MAX_LIGHTS_COUNT; ++i) {
    LightSourceState& l = s.lights[size_t(i)];
    const float f = 0.1f * float(i);
    l.enabled = true;
    const double w = i % 2 == 0 ? 1.0 : 0.0;
    // Position through the modelview (translate z by -3): w = 1 moves.
    l.position = {double(f - 0.4f), double(1 - f), 2 - 3 * w, w};
    l.diffuse = l.specular = l.ambient = {double(0.3f + f / 2), double(0.4f),
                                          double(0.5f - f / 2), 1};
    l.spot_direction = {0, double(-0.2f), -1};
    l.spot_cutoff = 60 + i;
    l.spot_exponent = 2 + i;
    l.constant_attenuation = double(1 + f);
    l.linear_attenuation = double(f);
    l.quadratic_attenuation = double(f / 2);
  }
  int checked = 0;
  for (const VPoutputvertex& v : out) {
    const float* p = &ThePatch().p[3 * v.vertex];
    const float* nn = &ThePatch().n[3 * v.vertex];
    const double eye[3] = {p[0], p[1], p[2] - 3.0};
    const double normal[3] = {nn[0], nn[1], nn[2]};
    const double white[4] = {1, 1, 1, 1};
    double ref[4];
    analysis::LightVertexReference(s, eye, normal, white, ref);
    const double got[4] = {v.r, v.g, v.b, v.a};
    for (int k = 0; k < 4; ++k) {
      EXPECT_LE(std::fabs(got[k] - ref[k]) * 255, 1.0) << "vertex " << v.vertex << " channel " << k;
      // On the 8-bit grid.
      EXPECT_EQ(got[k] * 255, std::round(got[k] * 255));
    }
    ++checked;
  }
  EXPECT_EQ(checked, n);
}

// ------------------------------------------------------ defined behaviour --

struct NormalCase {
  const char* name;
  float n[3];
  bool normalize;
};

// Zero-length normals light as emission + ambient only (both modes); a
// non-unit normal without VP_NORMALIZE scales the diffuse term by its length
// (GL), with VP_NORMALIZE it is made unit.
TEST(LightingNormals, ZeroAndNonUnitNormalsAsDefined) {
  for (VPenum mode : {VP_UNIFORM_FIXED, VP_FLOAT32}) {
    auto draw = [&](const float n[3], bool normalize) {
      ContextPtr ctx = MakeCurrentContext();
      Camera();
      vpHint(VP_PRECISION_MODE, mode);
      const float pos[4] = {0, 0, 1, 0};  // directional, along +z
      vpLightfv(VP_LIGHT0, VP_POSITION, pos);
      const float emission[4] = {0.1f, 0.0f, 0.0f, 1}, amb[4] = {0.2f, 0.2f, 0.2f, 1};
      vpMaterialfv(VP_FRONT, VP_EMISSION, emission);
      vpLightModelfv(VP_LIGHT_MODEL_AMBIENT, amb);
      vpEnable(VP_LIGHTING);
      vpEnable(VP_LIGHT0);
      if (normalize) vpEnable(VP_NORMALIZE);
      vpNormal3f(n[0], n[1], n[2]);
      vpEnableClientState(VP_VERTEX_ARRAY);
      vpVertexPointer(3, VP_FLOAT, 0, ThePatch().p.data());
      vpDrawArrays(VP_TRIANGLES, 0, 3);
      vpSwapBuffers();
      EXPECT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
      const std::vector<VPoutputvertex> out = ReadAllOutput();
      return std::array<double, 3>{out[0].r, out[0].g, out[0].b};
    };
    const double lsb = mode == VP_FLOAT32 ? 1e-6 : 1.0 / 255;
    // emission + 0.2 x 0.2 ambient: (0.14, 0.04, 0.04); diffuse 0.8 x N.L.
    const float zero[3] = {0, 0, 0}, half[3] = {0, 0, 0.5f}, unit[3] = {0, 0, 1},
                longer[3] = {0, 0, 3};
    for (bool normalize : {false, true}) {
      const auto z = draw(zero, normalize);
      EXPECT_NEAR(z[0], 0.14, lsb);
      EXPECT_NEAR(z[1], 0.04, lsb);
    }
    EXPECT_NEAR(draw(half, false)[1], 0.04 + 0.8 * 0.5, lsb);
    EXPECT_NEAR(draw(half, true)[1], 0.04 + 0.8, lsb);
    EXPECT_NEAR(draw(unit, false)[1], 0.84, lsb);
    EXPECT_NEAR(draw(longer, true)[1], 0.84, lsb);
    EXPECT_NEAR(draw(longer, false)[1], 1.0, lsb);  // 0.04 + 2.4, clamped
  }
}

TEST(LightingApi, PositionTransformedByTheModelviewAtTheCall) {
  auto colours = [](bool through_modelview) {
    ContextPtr ctx = MakeCurrentContext();
    LitState();
    vpPushMatrix();
    if (through_modelview) {
      vpLoadIdentity();
      vpTranslatef(0.5f, 0.25f, -1);
      const float p[4] = {0, 0, 0, 1};
      vpLightfv(VP_LIGHT0, VP_POSITION, p);
    } else {
      vpLoadIdentity();
      const float p[4] = {0.5f, 0.25f, -1, 1};
      vpLightfv(VP_LIGHT0, VP_POSITION, p);
    }
    vpPopMatrix();  // the later modelview change does not move the light
    vpDrawArrays(VP_TRIANGLES, 0, 12);
    vpSwapBuffers();
    std::vector<double> c;
    for (const VPoutputvertex& v : ReadAllOutput()) c.insert(c.end(), {v.r, v.g, v.b});
    return c;
  };
  EXPECT_EQ(colours(true), colours(false));
}

TEST(LightingApi, ColourBitsAndUnlitColours) {
  ContextPtr ctx = MakeCurrentContext();
  Camera();
  vpPrecisioni(VP_COLOR_BITS, 5);
  VPint bits = 0;
  vpGetIntegerv(VP_COLOR_BITS, &bits);
  EXPECT_EQ(bits, 5);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpEnableClientState(VP_COLOR_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, ThePatch().p.data());
  vpColorPointer(4, VP_FLOAT, 0, ThePatch().c.data());
  vpDrawArrays(VP_TRIANGLES, 0, 12);
  vpSwapBuffers();
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  for (const VPoutputvertex& v : ReadAllOutput()) {
    const float* c = &ThePatch().c[4 * v.vertex];
    EXPECT_EQ(v.r, std::round(c[0] * 31.0) / 31.0);
    EXPECT_EQ(v.b, std::round(c[2] * 31.0) / 31.0);
  }
  VPframestats stats;
  vpGetFrameStats(&stats);
  EXPECT_GT(stats.bus_colour_bytes, 0u);
  EXPECT_EQ(stats.bus_normal_bytes, 0u);  // lighting off: no normals sent
  EXPECT_EQ(stats.lit_vertices, 0u);
}

TEST(LightingApi, SkippedWorkIsCountedAndCostsNothing) {
  auto stat = [](const char* group, const char* name) {
    for (VPuint i = 0; i < vpGetStatCount(); ++i) {
      VPstatinfo info;
      vpGetStat(i, &info);
      if (std::string(info.group) == group && std::string(info.name) == name) return info.value;
    }
    ADD_FAILURE() << group << "." << name;
    return 0.0;
  };
  ContextPtr ctx = MakeCurrentContext();
  LitState();  // lights 0-2 of 8 enabled
  vpDrawArrays(VP_TRIANGLES, 0, 12);
  vpSwapBuffers();
  EXPECT_EQ(stat("lighting", "lit_vertices"), 12);
  EXPECT_EQ(stat("lighting", "light_evaluations"), 36);
  EXPECT_EQ(stat("lighting", "skipped_lights"), 60);
  const double three_lights = stat("lighting", "issues");
  vpDisable(VP_LIGHT2);
  vpDrawArrays(VP_TRIANGLES, 0, 12);
  vpSwapBuffers();
  EXPECT_LT(stat("lighting", "issues"), three_lights);
  // A black material with a black scene: nothing evaluated.
  const float black[4] = {0, 0, 0, 1};
  for (VPenum p : {VP_AMBIENT, VP_DIFFUSE, VP_SPECULAR}) vpMaterialfv(VP_FRONT, p, black);
  vpLightModelfv(VP_LIGHT_MODEL_AMBIENT, black);
  vpDrawArrays(VP_TRIANGLES, 0, 12);
  vpSwapBuffers();
  EXPECT_EQ(stat("lighting", "black_vertices"), 12);
  for (const VPoutputvertex& v : ReadAllOutput()) EXPECT_EQ(v.r + v.g + v.b, 0);
}

}  // namespace
}  // namespace vpsim::api_test
