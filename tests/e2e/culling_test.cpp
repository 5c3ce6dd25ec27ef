// Node culling through the whole API (driver/node_culling.h): for random
// views of real meshes, the same frame drawn with and without
// VP_NODE_CULLING gives bit-identical output for every vertex that is still
// sent, the triangles that are no longer drawn are all ones GL would not
// draw (exactly in double: all three vertices beyond one clip plane, or a
// culled face; and on the chip's own window coordinates where it output
// all three), and culling does skip work where it should.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "api/context.h"
#include "tests/e2e/e2e_test_util.h"
#include "vpsim/vp.h"
#include "workloads/camera_path.h"
#include "workloads/mesh_loader.h"

namespace vpsim {
namespace {

using Tri = std::array<uint32_t, 3>;
using M4 = std::array<double, 16>;

M4 Mul(const M4& a, const M4& b) {
  M4 c{};
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[col * 4 + k];
      c[col * 4 + row] = s;
    }
  }
  return c;
}

M4 FrustumMatrix(double l, double r, double b, double t, double n, double f) {
  M4 p{};
  p[0] = 2 * n / (r - l);
  p[5] = 2 * n / (t - b);
  p[8] = (r + l) / (r - l);
  p[9] = (t + b) / (t - b);
  p[10] = -(f + n) / (f - n);
  p[11] = -1;
  p[14] = -2 * f * n / (f - n);
  return p;
}

// gluLookAt.
M4 LookAt(const double eye[3], const double target[3], const double up[3]) {
  double f[3], s[3], u[3];
  for (int i = 0; i < 3; ++i) f[i] = target[i] - eye[i];
  const double fl = std::hypot(f[0], f[1], f[2]);
  for (double& v : f) v /= fl;
  s[0] = f[1] * up[2] - f[2] * up[1];
  s[1] = f[2] * up[0] - f[0] * up[2];
  s[2] = f[0] * up[1] - f[1] * up[0];
  const double sl = std::hypot(s[0], s[1], s[2]);
  for (double& v : s) v /= sl;
  u[0] = s[1] * f[2] - s[2] * f[1];
  u[1] = s[2] * f[0] - s[0] * f[2];
  u[2] = s[0] * f[1] - s[1] * f[0];
  M4 m{};
  for (int c = 0; c < 3; ++c) {
    m[4 * c + 0] = s[c];
    m[4 * c + 1] = u[c];
    m[4 * c + 2] = -f[c];
  }
  m[15] = 1;
  for (int r = 0; r < 3; ++r) {
    m[12 + r] = -(m[r] * eye[0] + m[4 + r] * eye[1] + m[8 + r] * eye[2]);
  }
  return m;
}

Tri Canonical(Tri t) {  // the same triangle, same winding, smallest first
  while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
  return t;
}

double Stat(const char* group, const char* name) {
  const VPuint n = vpGetStatCount();
  for (VPuint i = 0; i < n; ++i) {
    VPstatinfo info;
    vpGetStat(i, &info);
    if (std::strcmp(info.group, group) == 0 &&
        std::strcmp(info.name, name) == 0) {
      return info.value;
    }
  }
  ADD_FAILURE() << "no statistic " << group << "." << name;
  return 0;
}

struct Frame {
  std::vector<VPoutputvertex> out;
  std::map<uint32_t, size_t> by_source;  // source vertex -> output index
  std::multiset<Tri> triangles;          // source ids, canonical
};

// The chip's triangles of the last frame, as source vertex ids.
Frame ReadFrame(VPcontext* context) {
  Frame f;
  const VPuint n = vpGetOutputVertexCount();
  f.out.resize(n);
  vpReadOutputVertices(0, n, f.out.data());
  for (size_t i = 0; i < f.out.size(); ++i) f.by_source[f.out[i].vertex] = i;
  const Chip& chip = reinterpret_cast<Context*>(context)->driver().chip();
  const FrameOutput& output = chip.last_frame_output();
  for (const DrawRecord& d : output.draws) {
    const uint32_t* idx = nullptr;
    int64_t offset = d.first_vertex;
    if (d.index_buffer != 0) {
      const std::vector<uint32_t>* held = chip.ResidentIndices(d.index_buffer);
      EXPECT_NE(held, nullptr);
      if (held == nullptr) return f;
      idx = held->data() + d.first_index;
      offset -= d.index_base;
    } else {
      idx = output.indices.data() + d.first_index;
    }
    for (uint32_t t = 0; t + 3 <= d.index_count; t += 3) {
      Tri tri;
      for (int k = 0; k < 3; ++k)
        tri[k] = f.out[size_t(int64_t(idx[t + k]) + offset)].vertex;
      f.triangles.insert(Canonical(tri));
    }
  }
  return f;
}

struct CullSetup {
  VPenum face = VP_BACK;
  VPenum front = VP_CCW;
  VPint mask = VP_NODE_CULL_FRUSTUM | VP_NODE_CULL_BACK_FACE;
  bool face_culling = true;  // VP_CULL_FACE
  bool resident = true;      // static element buffer, else client indices
};

class CullingTest : public testing::Test {
 protected:
  bool Load(const std::string& path) {
    if (!std::filesystem::exists(path)) return false;
    const Status s = LoadMesh(path, &mesh_);
    EXPECT_TRUE(s.ok()) << s.message();
    context_ = e2e_test::CreateMeshContext(mesh_, &element_);
    vpHint(VP_PRECISION_MODE, VP_VIEW_DEPENDENT);
    EXPECT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
    radius_ = BoundingRadius(mesh_, center_);
    return true;
  }
  void TearDown() override {
    if (context_ != nullptr) vpDestroyContext(context_);
  }

  // Draws one frame of (projection, modelview) with culling as set.
  Frame Draw(const M4& projection, const M4& modelview, int width, int height,
             const CullSetup& setup, bool cull) {
    vpViewport(0, 0, width, height);
    vpMatrixMode(VP_PROJECTION);
    vpLoadMatrixd(projection.data());
    vpMatrixMode(VP_MODELVIEW);
    vpLoadMatrixd(modelview.data());
    vpCullFace(setup.face);
    vpFrontFace(setup.front);
    vpPrecisioni(VP_NODE_CULLING, cull ? setup.mask : 0);
    if (setup.face_culling) {
      vpEnable(VP_CULL_FACE);
    } else {
      vpDisable(VP_CULL_FACE);
    }
    vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, setup.resident ? element_ : 0);
    vpDrawElements(VP_TRIANGLES, VPsizei(mesh_.indices.size()), VP_UNSIGNED_INT,
                   setup.resident ? nullptr : mesh_.indices.data());
    vpSwapBuffers();
    EXPECT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
    return ReadFrame(context_);
  }

  struct Totals {
    uint64_t views = 0, culled_draws = 0, declined = 0, skipped_vertices = 0;
    uint64_t dropped_frustum = 0, dropped_faces = 0, chip_checked = 0;
  };

  // The frame with and without culling; the checks of the file comment.
  void Compare(const M4& projection, const M4& modelview, int width, int height,
               const CullSetup& setup, Totals* totals) {
    const Frame off = Draw(projection, modelview, width, height, setup, false);
    const Frame on = Draw(projection, modelview, width, height, setup, true);
    ++totals->views;
    totals->culled_draws += uint64_t(Stat("driver", "culled_draws"));
    totals->declined += uint64_t(Stat("driver", "cull_declined_draws"));
    ASSERT_EQ(off.out.size(), mesh_.vertex_count());
    ASSERT_LE(on.out.size(), off.out.size());
    totals->skipped_vertices += off.out.size() - on.out.size();
    // Every vertex still sent: the same output, bit for bit.
    for (const VPoutputvertex& v : on.out) {
      const VPoutputvertex& w = off.out[off.by_source.at(v.vertex)];
      ASSERT_EQ(std::memcmp(&v.x, &w.x, sizeof v.x), 0)
          << "vertex " << v.vertex;
      ASSERT_EQ(std::memcmp(&v.y, &w.y, sizeof v.y), 0)
          << "vertex " << v.vertex;
      ASSERT_EQ(std::memcmp(&v.z, &w.z, sizeof v.z), 0)
          << "vertex " << v.vertex;
      ASSERT_EQ(std::memcmp(&v.w, &w.w, sizeof v.w), 0)
          << "vertex " << v.vertex;
      ASSERT_EQ(v.clipped, w.clipped);
      ASSERT_EQ(v.bits, w.bits);
    }
    // Without culling every triangle of the mesh is drawn.
    ASSERT_EQ(off.triangles.size(), mesh_.triangle_count());
    const M4 clip_from_object = Mul(projection, modelview);
    const double front = setup.front == VP_CCW ? 1 : -1;
    for (const Tri& t : off.triangles) {
      if (on.triangles.count(t) == off.triangles.count(t)) continue;
      // Dropped: GL would not draw it.
      double c[3][4];
      for (int k = 0; k < 3; ++k) {
        const float* p = &mesh_.positions[3 * size_t(t[k])];
        for (int r = 0; r < 4; ++r) {
          c[k][r] = clip_from_object[r] * p[0] +
                    clip_from_object[4 + r] * p[1] +
                    clip_from_object[8 + r] * p[2] + clip_from_object[12 + r];
        }
      }
      bool beyond = false;
      for (int a = 0; a < 3 && (setup.mask & VP_NODE_CULL_FRUSTUM); ++a) {
        bool below = true, above = true;
        for (int k = 0; k < 3; ++k) {
          below &= c[k][a] < -c[k][3];
          above &= c[k][a] > c[k][3];
        }
        beyond |= below || above;
      }
      if (beyond) {
        ++totals->dropped_frustum;
        continue;
      }
      ASSERT_TRUE(setup.face_culling && (setup.mask & VP_NODE_CULL_BACK_FACE))
          << "triangle " << t[0] << " " << t[1] << " " << t[2]
          << " dropped inside the frustum";
      // det[x y w] of the clip coordinates: twice the window area times w0 w1
      // w2.
      const double det = c[0][0] * (c[1][1] * c[2][3] - c[1][3] * c[2][1]) -
                         c[0][1] * (c[1][0] * c[2][3] - c[1][3] * c[2][0]) +
                         c[0][3] * (c[1][0] * c[2][1] - c[1][1] * c[2][0]);
      if (setup.face == VP_BACK) {
        ASSERT_LE(det * front, 0) << "front face dropped";
      } else if (setup.face == VP_FRONT) {
        ASSERT_GT(det * front, 0) << "back face dropped";
      }
      ++totals->dropped_faces;
      // The chip's own window positions, where it kept all three and the
      // tolerance decides the facing: each vertex within tol of its exact
      // place changes twice the area (b - a) x (c - a) by at most
      // 2 tol (|b - a| + |c - a|) + 4 tol^2, so an exact area beyond that
      // keeps its sign on the chip. Smaller triangles (sub-pixel, edge-on)
      // the guarantee leaves undetermined.
      const VPoutputvertex* v[3];
      bool all_in = true;
      double win[3][2];
      for (int k = 0; k < 3; ++k) {
        v[k] = &off.out[off.by_source.at(t[k])];
        all_in &= v[k]->clipped == 0 && c[k][3] > 0;
        win[k][0] = (c[k][0] / c[k][3] + 1) * 0.5 * width;
        win[k][1] = (c[k][1] / c[k][3] + 1) * 0.5 * height;
      }
      if (!all_in || setup.face == VP_FRONT_AND_BACK) continue;
      const double e1[2] = {win[1][0] - win[0][0], win[1][1] - win[0][1]};
      const double e2[2] = {win[2][0] - win[0][0], win[2][1] - win[0][1]};
      const double exact_area = e1[0] * e2[1] - e1[1] * e2[0];
      const double tol = 1.0;  // VP_SCREEN_TOLERANCE's default
      if (std::fabs(exact_area) <=
          2 * tol * (std::hypot(e1[0], e1[1]) + std::hypot(e2[0], e2[1])) +
              4 * tol * tol) {
        continue;
      }
      const double area = (v[1]->x - v[0]->x) * (v[2]->y - v[0]->y) -
                          (v[2]->x - v[0]->x) * (v[1]->y - v[0]->y);
      if (setup.face == VP_BACK) {
        EXPECT_LE(area * front, 0) << "chip shows a front face";
      } else {
        EXPECT_GT(area * front, 0) << "chip shows a back face";
      }
      ++totals->chip_checked;
    }
    // Nothing drawn that was not drawn before.
    for (const Tri& t : on.triangles) ASSERT_GT(off.triangles.count(t), 0u);
  }

  Mesh mesh_;
  VPcontext* context_ = nullptr;
  VPuint element_ = 0;
  double center_[3] = {0, 0, 0};
  double radius_ = 1;
};

struct MeshParam {
  std::string name;
  std::string path;
};

std::string MeshName(const testing::TestParamInfo<MeshParam>& info) {
  return info.param.name;
}

class CullingRandomViews : public CullingTest,
                           public testing::WithParamInterface<MeshParam> {};

TEST_P(CullingRandomViews, SameSurvivorsWithAndWithoutCulling) {
  if (!Load(GetParam().path)) GTEST_SKIP() << GetParam().path << " not present";
  std::mt19937_64 rng(0xc011 + mesh_.vertex_count());
  std::uniform_real_distribution<double> unit(0, 1);
  const VPenum faces[3] = {VP_BACK, VP_FRONT, VP_FRONT_AND_BACK};
  Totals totals;
  constexpr int kViews = 120;
  for (int view = 0; view < kViews; ++view) {
    // From inside the bounding box (0.2 r) to far (50 r), any direction,
    // looking near the centre; off-centre frusta and wide to narrow fields.
    const double distance =
        radius_ * std::exp(std::log(0.2) + unit(rng) * std::log(250.0));
    const double theta = std::acos(2 * unit(rng) - 1),
                 phi = 2 * M_PI * unit(rng);
    const double eye[3] = {
        center_[0] + distance * std::sin(theta) * std::cos(phi),
        center_[1] + distance * std::sin(theta) * std::sin(phi),
        center_[2] + distance * std::cos(theta)};
    double target[3];
    for (int a = 0; a < 3; ++a)
      target[a] = center_[a] + radius_ * (unit(rng) - 0.5);
    const double up[3] = {0, 1, 0.1};
    const double near_plane =
        std::max(distance * 1e-3, (distance - radius_) * unit(rng));
    const double far_plane =
        near_plane * (std::exp(unit(rng) * std::log(1e4)) + 1.01);
    const double top =
        near_plane * std::tan((10 + 100 * unit(rng)) * M_PI / 360);
    const double right = top * (0.6 + unit(rng));
    const double shift = (2 * unit(rng) - 1) * right;
    const M4 projection = FrustumMatrix(-right + shift, right + shift, -top,
                                        top, near_plane, far_plane);
    CullSetup setup;
    setup.mask = VPint(1 + view % 3);  // frustum, back-face, both
    setup.face = view % 11 == 7 ? faces[2] : faces[(view / 3) % 2];
    setup.front = (view / 6) % 2 == 0 ? VP_CCW : VP_CW;
    setup.face_culling = view % 13 != 4;
    setup.resident = (view / 2) % 2 == 0;
    Compare(projection, LookAt(eye, target, up), 1024, 768, setup, &totals);
    if (HasFatalFailure()) FAIL() << "view " << view;
  }
  std::printf(
      "%s: %llu views, %llu culled draws, %llu declined, %llu vertices "
      "skipped, "
      "%llu triangles dropped by frustum, %llu by face (%llu checked on the "
      "chip)\n",
      GetParam().name.c_str(), (unsigned long long)totals.views,
      (unsigned long long)totals.culled_draws,
      (unsigned long long)totals.declined,
      (unsigned long long)totals.skipped_vertices,
      (unsigned long long)totals.dropped_frustum,
      (unsigned long long)totals.dropped_faces,
      (unsigned long long)totals.chip_checked);
  EXPECT_GT(totals.culled_draws, 0u);
  EXPECT_GT(totals.dropped_frustum, 0u);
  EXPECT_GT(totals.dropped_faces, 0u);
}

const std::string kBundled =
    std::string(VPSIM_SOURCE_DIR) +
    "/data/meshes/stanford_bunny_bun_zipper_res3.ply.xz";
const std::string kShared = VPSIM_SHARED_MESHES;

INSTANTIATE_TEST_SUITE_P(
    Meshes, CullingRandomViews,
    testing::Values(MeshParam{"BundledBunny", kBundled},
                    MeshParam{"Sphere", kShared + "/odedstein_sphere.obj.xz"},
                    MeshParam{"Fandisk", kShared + "/ajc_fandisk.obj.xz"},
                    MeshParam{"Teapot", kShared + "/ajc_teapot.obj.xz"}),
    MeshName);

TEST_F(CullingTest, InsideTheBunnysBoxLookingOutSkipsMostNodes) {
  ASSERT_TRUE(Load(kBundled));
  // At the centre, looking along +x with a 60 degree field: most of the
  // bunny is behind or beside the eye.
  double target[3] = {center_[0] + 1, center_[1], center_[2]};
  const double up[3] = {0, 1, 0};
  const double n = radius_ * 0.01;
  const M4 projection =
      FrustumMatrix(-n * 0.577, n * 0.577, -n * 0.577, n * 0.577, n, n * 100);
  CullSetup setup;
  setup.mask = VP_NODE_CULL_FRUSTUM;
  Totals totals;
  Compare(projection, LookAt(center_, target, up), 1024, 1024, setup, &totals);
  EXPECT_EQ(Stat("driver", "culled_draws"), 1);
  EXPECT_GT(Stat("driver", "cull_nodes_frustum"), 0);
  EXPECT_GT(Stat("driver", "cull_vertices_frustum"),
            0.3 * double(mesh_.vertex_count()));
  EXPECT_EQ(Stat("driver", "cull_nodes_back_face"), 0);
  // Skipped vertices are neither sent nor transformed.
  EXPECT_EQ(Stat("transform", "vertices"), Stat("driver", "vertices_sent"));
  EXPECT_LT(Stat("driver", "vertices_sent"),
            0.7 * double(mesh_.vertex_count()));
  EXPECT_GT(totals.dropped_frustum, 0u);
}

TEST_F(CullingTest, BackViewSkipsBackFacesWhenTheIndicesAreSentAnyway) {
  ASSERT_TRUE(Load(kBundled));
  // The bunny from behind (-z), close enough to fill the view.
  const double eye[3] = {center_[0], center_[1], center_[2] - 3 * radius_};
  const double up[3] = {0, 1, 0};
  const double n = radius_;
  const M4 projection =
      FrustumMatrix(-n * 0.4, n * 0.4, -n * 0.4, n * 0.4, n, n * 100);
  CullSetup setup;
  setup.mask = VP_NODE_CULL_BACK_FACE;
  setup.resident = false;  // client indices: per-frame indices either way
  Totals totals;
  Compare(projection, LookAt(eye, center_, up), 1024, 1024, setup, &totals);
  EXPECT_EQ(Stat("driver", "culled_draws"), 1);
  EXPECT_GT(Stat("driver", "cull_nodes_back_face"), 0);
  // Fewer than the half that faces away: a node goes only when its whole
  // normal cone does, and the bundled bunny's nodes are coarse.
  EXPECT_GT(Stat("driver", "cull_triangles_back_face"),
            0.05 * double(mesh_.triangle_count()));
  EXPECT_GT(Stat("driver", "cull_vertices_back_face"), 0);
  EXPECT_EQ(Stat("driver", "cull_triangles_frustum"), 0);
  EXPECT_GT(totals.dropped_faces, 0u);
  // Without VP_CULL_FACE nothing is culled by face.
  setup.face_culling = false;
  Compare(projection, LookAt(eye, center_, up), 1024, 1024, setup, &totals);
  EXPECT_EQ(Stat("driver", "culled_draws"), 0);
  EXPECT_EQ(Stat("driver", "cull_triangles_back_face"), 0);
  // With the resident indices, the per-frame indices would cost more than
  // the skipped vertices save: sent whole, counted as declined.
  setup.face_culling = true;
  setup.resident = true;
  Compare(projection, LookAt(eye, center_, up), 1024, 1024, setup, &totals);
  EXPECT_EQ(Stat("driver", "cull_declined_draws"), 1);
  EXPECT_EQ(Stat("driver", "culled_draws"), 0);
  EXPECT_GT(Stat("driver", "cull_declined_triangles"), 0);
  EXPECT_EQ(Stat("driver", "vertices_sent"), double(mesh_.vertex_count()));
}

}  // namespace
}  // namespace vpsim
