// External oracle (DESIGN.md, "Accuracy contract"): the same lit scene drawn
// through Mesa's fixed-function pipeline (OSMesa, llvmpipe) in
// glRenderMode(GL_FEEDBACK) with GL_3D_COLOR, and through vpsim's float32
// path; window coordinates and colours must agree within float rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "vpsim/vp.h"

#if VPSIM_HAVE_OSMESA
#include <GL/osmesa.h>
#include <GL/gl.h>
#endif

#if VPSIM_HAVE_OSMESA && defined(__SANITIZE_ADDRESS__)
// Mesa keeps allocations of its own past OSMesaDestroyContext (buffers made
// by OSMesaMakeCurrent); LeakSanitizer is told about Mesa's, not vpsim's.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
#endif

namespace {

constexpr int kWidth = 256, kHeight = 256;

struct Vertex {
  float p[3], n[3];
};

// A bumpy open sphere patch in front of the camera: unit and non-unit
// normals (the scene enables NORMALIZE), every vertex inside the frustum.
std::vector<Vertex> Mesh() {
  std::vector<Vertex> grid;
  const int nu = 12, nv = 10;
  auto at = [&](int i, int j) {
    const double u = -1.0 + 2.0 * i / nu, v = -0.9 + 1.8 * j / nv;
    const double r = 1.0 + 0.08 * std::sin(3 * u) * std::cos(4 * v);
    Vertex out;
    out.p[0] = float(r * std::sin(u) * std::cos(v));
    out.p[1] = float(r * std::sin(v));
    out.p[2] = float(r * std::cos(u) * std::cos(v));
    const float len = 1.0f + 0.5f * float((i + j) % 3);  // non-unit normals
    out.n[0] = float(std::sin(u) * std::cos(v)) * len;
    out.n[1] = float(std::sin(v)) * len;
    out.n[2] = float(std::cos(u) * std::cos(v)) * len;
    return out;
  };
  std::vector<Vertex> tris;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const Vertex a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      for (const Vertex& v : {a, b, c, a, c, d}) tris.push_back(v);
    }
  }
  return tris;
}

struct LitVertex {
  double x, y, z, rgba[4];
};

// The scene's state, issued through one function per API so that both
// receive exactly the same calls.
struct Scene {
  float light0_pos[4] = {-2, 3, 4, 0};  // directional
  float light1_pos[4] = {1.5f, 0.5f, 2.5f, 1};  // point, attenuated
  float light2_pos[4] = {0, 2.5f, 1.5f, 1};     // spot
  float light2_dir[3] = {0, -1, -0.5f};
  float white[4] = {1, 1, 1, 1};
  float warm[4] = {1.0f, 0.7f, 0.4f, 1};
  float dim[4] = {0.1f, 0.1f, 0.15f, 1};
  float mat_ambient[4] = {0.25f, 0.2f, 0.2f, 1};
  float mat_diffuse[4] = {0.6f, 0.55f, 0.5f, 0.8f};
  float mat_specular[4] = {0.7f, 0.7f, 0.7f, 1};
  float mat_emission[4] = {0.02f, 0.0f, 0.05f, 1};
  float model_ambient[4] = {0.1f, 0.1f, 0.1f, 1};
};

#if VPSIM_HAVE_OSMESA
std::vector<LitVertex> DrawMesa(const std::vector<Vertex>& mesh, const Scene& s, bool local_viewer) {
  std::vector<unsigned char> pixels(size_t(kWidth) * kHeight * 4);
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  EXPECT_NE(ctx, nullptr);
  if (ctx == nullptr) return {};
  EXPECT_TRUE(OSMesaMakeCurrent(ctx, pixels.data(), GL_UNSIGNED_BYTE, kWidth, kHeight));
  glViewport(0, 0, kWidth, kHeight);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glFrustum(-0.6, 0.6, -0.6, 0.6, 1.0, 20.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glLightfv(GL_LIGHT0, GL_POSITION, s.light0_pos);  // in eye space
  glTranslatef(0.1f, -0.05f, -4.0f);
  glRotatef(25, 0.3f, 1, 0.1f);
  glScalef(1.1f, 1.1f, 1.1f);
  glLightfv(GL_LIGHT1, GL_POSITION, s.light1_pos);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, s.warm);
  glLightfv(GL_LIGHT1, GL_SPECULAR, s.warm);
  glLightf(GL_LIGHT1, GL_CONSTANT_ATTENUATION, 0.5f);
  glLightf(GL_LIGHT1, GL_LINEAR_ATTENUATION, 0.2f);
  glLightf(GL_LIGHT1, GL_QUADRATIC_ATTENUATION, 0.05f);
  glLightfv(GL_LIGHT2, GL_POSITION, s.light2_pos);
  glLightfv(GL_LIGHT2, GL_SPOT_DIRECTION, s.light2_dir);
  glLightf(GL_LIGHT2, GL_SPOT_CUTOFF, 40);
  glLightf(GL_LIGHT2, GL_SPOT_EXPONENT, 6);
  glLightfv(GL_LIGHT2, GL_DIFFUSE, s.white);
  glLightfv(GL_LIGHT2, GL_AMBIENT, s.dim);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, s.model_ambient);
  glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, local_viewer ? 1 : 0);
  glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, s.mat_ambient);
  glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, s.mat_diffuse);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, s.mat_specular);
  glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, s.mat_emission);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 24);
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHT1);
  glEnable(GL_LIGHT2);
  glEnable(GL_NORMALIZE);
  std::vector<GLfloat> feedback(mesh.size() * 8 + 64);
  glFeedbackBuffer(GLsizei(feedback.size()), GL_3D_COLOR, feedback.data());
  glRenderMode(GL_FEEDBACK);
  glBegin(GL_TRIANGLES);
  for (const Vertex& v : mesh) {
    glNormal3fv(v.n);
    glVertex3fv(v.p);
  }
  glEnd();
  const GLint n = glRenderMode(GL_RENDER);
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
  std::vector<LitVertex> out;
  for (GLint i = 0; i < n;) {
    const int token = int(feedback[size_t(i++)]);
    EXPECT_EQ(token, GL_POLYGON_TOKEN);
    if (token != GL_POLYGON_TOKEN) break;
    const int count = int(feedback[size_t(i++)]);
    EXPECT_EQ(count, 3);  // every triangle inside the view volume: not clipped
    for (int k = 0; k < count; ++k, i += 7) {
      const GLfloat* f = &feedback[size_t(i)];
      out.push_back({f[0], f[1], f[2], {f[3], f[4], f[5], f[6]}});
    }
  }
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(ctx);
  return out;
}
#endif

std::vector<LitVertex> DrawVpsim(const std::vector<Vertex>& mesh, const Scene& s, bool local_viewer) {
  VPcontext* ctx = vpCreateContext();
  vpMakeCurrent(ctx);
  vpHint(VP_PRECISION_MODE, VP_FLOAT32);
  vpViewport(0, 0, kWidth, kHeight);
  vpMatrixMode(VP_PROJECTION);
  vpLoadIdentity();
  vpFrustum(-0.6, 0.6, -0.6, 0.6, 1.0, 20.0);
  vpMatrixMode(VP_MODELVIEW);
  vpLoadIdentity();
  vpLightfv(VP_LIGHT0, VP_POSITION, s.light0_pos);
  vpTranslatef(0.1f, -0.05f, -4.0f);
  vpRotatef(25, 0.3f, 1, 0.1f);
  vpScalef(1.1f, 1.1f, 1.1f);
  vpLightfv(VP_LIGHT1, VP_POSITION, s.light1_pos);
  vpLightfv(VP_LIGHT1, VP_DIFFUSE, s.warm);
  vpLightfv(VP_LIGHT1, VP_SPECULAR, s.warm);
  vpLightf(VP_LIGHT1, VP_CONSTANT_ATTENUATION, 0.5f);
  vpLightf(VP_LIGHT1, VP_LINEAR_ATTENUATION, 0.2f);
  vpLightf(VP_LIGHT1, VP_QUADRATIC_ATTENUATION, 0.05f);
  vpLightfv(VP_LIGHT2, VP_POSITION, s.light2_pos);
  vpLightfv(VP_LIGHT2, VP_SPOT_DIRECTION, s.light2_dir);
  vpLightf(VP_LIGHT2, VP_SPOT_CUTOFF, 40);
  vpLightf(VP_LIGHT2, VP_SPOT_EXPONENT, 6);
  vpLightfv(VP_LIGHT2, VP_DIFFUSE, s.white);
  vpLightfv(VP_LIGHT2, VP_AMBIENT, s.dim);
  vpLightModelfv(VP_LIGHT_MODEL_AMBIENT, s.model_ambient);
  vpLightModeli(VP_LIGHT_MODEL_LOCAL_VIEWER, local_viewer ? 1 : 0);
  vpMaterialfv(VP_FRONT_AND_BACK, VP_AMBIENT, s.mat_ambient);
  vpMaterialfv(VP_FRONT_AND_BACK, VP_DIFFUSE, s.mat_diffuse);
  vpMaterialfv(VP_FRONT_AND_BACK, VP_SPECULAR, s.mat_specular);
  vpMaterialfv(VP_FRONT_AND_BACK, VP_EMISSION, s.mat_emission);
  vpMaterialf(VP_FRONT_AND_BACK, VP_SHININESS, 24);
  vpEnable(VP_LIGHTING);
  vpEnable(VP_LIGHT0);
  vpEnable(VP_LIGHT1);
  vpEnable(VP_LIGHT2);
  vpEnable(VP_NORMALIZE);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpEnableClientState(VP_NORMAL_ARRAY);
  vpVertexPointer(3, VP_FLOAT, sizeof(Vertex), mesh.data()->p);
  vpNormalPointer(VP_FLOAT, sizeof(Vertex), mesh.data()->n);
  vpDrawArrays(VP_TRIANGLES, 0, VPsizei(mesh.size()));
  vpSwapBuffers();
  EXPECT_EQ(vpGetError(), VPenum(VP_NO_ERROR)) << vpGetErrorMessage();
  std::vector<VPoutputvertex> v(vpGetOutputVertexCount());
  vpReadOutputVertices(0, VPuint(v.size()), v.data());
  vpDestroyContext(ctx);
  std::vector<LitVertex> out;
  for (const VPoutputvertex& o : v) out.push_back({o.x, o.y, o.z, {o.r, o.g, o.b, o.a}});
  return out;
}

class MesaOracle : public testing::TestWithParam<bool> {};

TEST_P(MesaOracle, Float32PathMatchesMesaFeedback) {
#if !VPSIM_HAVE_OSMESA
  GTEST_SKIP() << "OSMesa (Debian libosmesa6-dev) was not found when this test was "
                  "configured: no Mesa oracle to compare with";
#else
  const bool local_viewer = GetParam();
  const std::vector<Vertex> mesh = Mesh();
  const Scene scene;
  const std::vector<LitVertex> mesa = DrawMesa(mesh, scene, local_viewer);
  const std::vector<LitVertex> chip = DrawVpsim(mesh, scene, local_viewer);
  ASSERT_EQ(mesa.size(), mesh.size());
  ASSERT_EQ(chip.size(), mesh.size());
  // Tolerances (float rounding): both sides work in IEEE single precision
  // but in different orders (Mesa transforms by MV then P in float, vpsim by
  // the P x MV the driver folded in double), so each coordinate carries a
  // few roundings of 2^-24 relative on either side, scaled by the viewport:
  // window x, y within 16 float ulps of the window size (16 * 2^-24 * 256 px
  // = 2.4e-4 px), depth within 16 ulps of 1. Colours: each light's term is
  // about 40 float operations (2^-24 relative each) on values <= 1, summed
  // over 3 lights, and llvmpipe's pow is exp2(y log2 x) by polynomials
  // rather than a correctly rounded pow: 2^-17 (128 ulps of 1). Measured:
  // 1.5e-5 px, 1.2e-7 and 8.3e-7.
  const double xy_tol = 16 * std::ldexp(1.0, -24) * kWidth;
  const double z_tol = 16 * std::ldexp(1.0, -24);
  const double colour_tol = std::ldexp(1.0, -17);
  double worst_xy = 0, worst_z = 0, worst_c = 0;
  for (size_t i = 0; i < mesh.size(); ++i) {
    worst_xy = std::max({worst_xy, std::fabs(chip[i].x - mesa[i].x), std::fabs(chip[i].y - mesa[i].y)});
    worst_z = std::max(worst_z, std::fabs(chip[i].z - mesa[i].z));
    for (int k = 0; k < 4; ++k) {
      worst_c = std::max(worst_c, std::fabs(chip[i].rgba[k] - mesa[i].rgba[k]));
      ASSERT_NEAR(chip[i].rgba[k], mesa[i].rgba[k], colour_tol) << "vertex " << i << " channel " << k;
    }
    ASSERT_NEAR(chip[i].x, mesa[i].x, xy_tol) << "vertex " << i;
    ASSERT_NEAR(chip[i].y, mesa[i].y, xy_tol) << "vertex " << i;
    ASSERT_NEAR(chip[i].z, mesa[i].z, z_tol) << "vertex " << i;
  }
  std::printf("[ mesa oracle ] %zu vertices: max |dxy| %.3g px, |dz| %.3g, |dcolour| %.3g\n",
              mesh.size(), worst_xy, worst_z, worst_c);
#endif
}

INSTANTIATE_TEST_SUITE_P(Viewer, MesaOracle, testing::Bool(),
                         [](const testing::TestParamInfo<bool>& p) {
                           return std::string(p.param ? "local_viewer" : "infinite_viewer");
                         });

}  // namespace
