// Node culling (driver/node_culling.h): over many random views of procedural
// meshes, every triangle the walk drops is one GL would not draw (all three
// vertices beyond one clip plane, or a culled face, evaluated exactly in
// double on the source vertices), a vertex is skipped only when all its
// triangles are, and nodes that straddle a plane are kept.
#include "driver/node_culling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "tests/driver/test_matrices.h"

namespace vpsim {
namespace {

using testing_matrices::Frustum;
using testing_matrices::Mat;

struct TestMesh {
  std::vector<float> positions;  // xyz in [-1, 1]^3: normalised already
  std::vector<uint32_t> indices;
};

// A UV sphere of radius r, counter-clockwise seen from outside.
TestMesh Sphere(double r, int rings, int segments) {
  TestMesh m;
  for (int i = 0; i <= rings; ++i) {
    const double theta = M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * M_PI * j / segments;
      m.positions.push_back(float(r * std::sin(theta) * std::cos(phi)));
      m.positions.push_back(float(r * std::sin(theta) * std::sin(phi)));
      m.positions.push_back(float(r * std::cos(theta)));
    }
  }
  auto at = [&](int i, int j) {
    return uint32_t(i * segments + (j % segments));
  };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      // Outward: theta grows downward from +z, phi counter-clockwise about z.
      if (i > 0) {
        for (uint32_t v : {at(i, j), at(i + 1, j), at(i, j + 1)})
          m.indices.push_back(v);
      }
      if (i + 1 < rings) {
        for (uint32_t v : {at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)})
          m.indices.push_back(v);
      }
    }
  }
  return m;
}

// Small random triangles in random orientations, each around a random point.
TestMesh Soup(std::mt19937_64& rng, int triangles) {
  std::uniform_real_distribution<double> box(-0.95, 0.95), small(-0.04, 0.04);
  TestMesh m;
  for (int t = 0; t < triangles; ++t) {
    const double c[3] = {box(rng), box(rng), box(rng)};
    for (int k = 0; k < 3; ++k) {
      for (int a = 0; a < 3; ++a)
        m.positions.push_back(float(c[a] + small(rng)));
      m.indices.push_back(uint32_t(3 * t + k));
    }
  }
  return m;
}

// A random view: eye at a random distance (inside the cube too), looking
// at a random point, random field of view and near plane.
Mat RandomView(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0, 1), sym(-1, 1);
  const double distance = std::exp(std::log(0.2) + unit(rng) * std::log(30.0));
  double dir[3] = {sym(rng), sym(rng), sym(rng)};
  const double dl = std::hypot(dir[0], dir[1], dir[2]);
  double eye[3], target[3];
  for (int a = 0; a < 3; ++a) {
    eye[a] = dir[a] / dl * distance;
    target[a] = 0.8 * sym(rng);
  }
  double f[3];
  for (int a = 0; a < 3; ++a) f[a] = target[a] - eye[a];
  const double fl = std::hypot(f[0], f[1], f[2]);
  for (double& v : f) v /= fl;
  const double up[3] = {0, 0, 1};
  double s[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2],
                 f[0] * up[1] - f[1] * up[0]};
  const double sl = std::hypot(s[0], s[1], s[2]);
  for (double& v : s) v /= sl;
  const double u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2],
                       s[0] * f[1] - s[1] * f[0]};
  Mat look;
  for (int c = 0; c < 3; ++c) {
    look.m[4 * c + 0] = s[c];
    look.m[4 * c + 1] = u[c];
    look.m[4 * c + 2] = -f[c];
  }
  for (int r = 0; r < 3; ++r) {
    look.m[12 + r] =
        -(look.m[r] * eye[0] + look.m[4 + r] * eye[1] + look.m[8 + r] * eye[2]);
  }
  const double near_plane = std::max(1e-3, distance * 0.05 * unit(rng));
  const double far_plane =
      near_plane * std::exp(unit(rng) * std::log(1e4)) + near_plane;
  const double top = near_plane * std::tan((10 + 100 * unit(rng)) * M_PI / 360);
  const double right = top * (0.5 + unit(rng));
  const double shift = sym(rng) * right;
  return Frustum(-right + shift, right + shift, -top, top, near_plane,
                 far_plane) *
         look;
}

void Clip(const double m[16], const float* p, double c[4]) {
  for (int r = 0; r < 4; ++r) {
    c[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
  }
}

// GL's frustum rule, exactly: all three vertices beyond the same plane.
bool BeyondOnePlane(const double m[16], const float* p0, const float* p1,
                    const float* p2) {
  double c[3][4];
  Clip(m, p0, c[0]);
  Clip(m, p1, c[1]);
  Clip(m, p2, c[2]);
  for (int a = 0; a < 3; ++a) {
    bool below = true, above = true;
    for (int k = 0; k < 3; ++k) {
      below &= c[k][a] < -c[k][3];
      above &= c[k][a] > c[k][3];
    }
    if (below || above) return true;
  }
  return false;
}

struct Checked {
  uint64_t frustum = 0, faces = 0, kept = 0;
};

// The property of the header, for one view.
void CheckView(const TestMesh& mesh, const Octree& tree, const CullingMesh& cm,
               const double m[16], const NodeCullingPolicy& policy,
               Checked* checked) {
  const double no_error[4] = {0, 0, 0, 0};
  CullResult r;
  CullNodes(cm, tree, m, no_error, policy, &r);
  const size_t triangles = mesh.indices.size() / 3;
  ASSERT_EQ(r.verdict.size(), size_t(cm.leaf_count));
  std::vector<uint8_t> used(tree.order.size(), 0);
  const double front = policy.front_is_ccw ? 1 : -1;
  for (size_t t = 0; t < triangles; ++t) {
    const uint32_t* v = &mesh.indices[3 * t];
    const float* p[3] = {&mesh.positions[3 * v[0]], &mesh.positions[3 * v[1]],
                         &mesh.positions[3 * v[2]]};
    if (r.KeepsTriangle(cm, t)) {
      ++checked->kept;
      for (int k = 0; k < 3; ++k) used[tree.inverse[v[k]]] = 1;
      continue;
    }
    if (policy.frustum && BeyondOnePlane(m, p[0], p[1], p[2])) {
      ++checked->frustum;
      continue;
    }
    ASSERT_TRUE(policy.back_face)
        << "triangle " << t << " dropped but inside the frustum";
    const double q[3][3] = {{p[0][0], p[0][1], p[0][2]},
                            {p[1][0], p[1][1], p[1][2]},
                            {p[2][0], p[2][1], p[2][2]}};
    const double det = ClipOrientation(m, q[0], q[1], q[2]) * front;
    if (policy.face == CullFaceMode::kBack) {
      EXPECT_LT(det, 0) << "front-facing triangle " << t << " dropped";
    } else if (policy.face == CullFaceMode::kFront) {
      EXPECT_GT(det, 0) << "back-facing triangle " << t << " dropped";
    }
    ++checked->faces;
  }
  // A vertex is sent exactly when a kept triangle uses it.
  for (uint32_t p = 0; p < tree.order.size(); ++p) {
    EXPECT_EQ(r.KeepsVertex(cm, p), used[p] != 0) << "position " << p;
  }
}

struct MeshCase {
  const char* name;
  TestMesh mesh;
};

TEST(NodeCulling, DroppedTrianglesAreOnesGlWouldNotDraw) {
  std::mt19937_64 rng(20261213);
  std::vector<MeshCase> meshes;
  meshes.push_back({"sphere", Sphere(0.9, 40, 60)});
  meshes.push_back({"soup", Soup(rng, 3000)});
  const BoundingCube cube{{0, 0, 0}, 1.0};
  const CullFaceMode faces[3] = {CullFaceMode::kBack, CullFaceMode::kFront,
                                 CullFaceMode::kFrontAndBack};
  for (const MeshCase& c : meshes) {
    const size_t n = c.mesh.positions.size() / 3;
    const Octree tree = BuildOctree(c.mesh.positions.data(), 3, n, cube, 16);
    const CullingMesh cm =
        BuildCullingMesh(tree, c.mesh.positions.data(), 3, cube,
                         c.mesh.indices.data(), c.mesh.indices.size());
    Checked checked;
    for (int view = 0; view < 300; ++view) {
      const Mat m = RandomView(rng);
      NodeCullingPolicy policy;
      policy.frustum = view % 3 != 1;
      policy.back_face = view % 3 != 0;
      policy.face = view % 17 == 5 ? faces[2] : faces[(view / 3) % 2];
      policy.front_is_ccw = (view / 6) % 2 == 0;
      CheckView(c.mesh, tree, cm, m.m, policy, &checked);
      if (testing::Test::HasFailure()) {
        FAIL() << c.name << " view " << view;
      }
    }
    // The property is not vacuous: both reasons dropped triangles.
    EXPECT_GT(checked.frustum, 0u) << c.name;
    EXPECT_GT(checked.faces, 0u) << c.name;
    EXPECT_GT(checked.kept, 0u) << c.name;
  }
}

TEST(NodeCulling, SphereFromOutsideDropsAboutTheBackHalf) {
  const TestMesh mesh = Sphere(0.9, 40, 60);
  const BoundingCube cube{{0, 0, 0}, 1.0};
  const Octree tree = BuildOctree(mesh.positions.data(), 3,
                                  mesh.positions.size() / 3, cube, 16);
  const CullingMesh cm =
      BuildCullingMesh(tree, mesh.positions.data(), 3, cube,
                       mesh.indices.data(), mesh.indices.size());
  // Eye on +x at distance 4 looking at the origin: z up.
  Mat look;
  const double rows[3][3] = {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}};  // s, u, -f
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) look.m[4 * c + r] = rows[r][c];
  }
  look.m[14] = -4;
  const Mat m = Frustum(-0.5, 0.5, -0.5, 0.5, 1, 100) * look;
  NodeCullingPolicy policy;
  policy.back_face = true;
  CullResult r;
  const double no_error[4] = {0, 0, 0, 0};
  CullNodes(cm, tree, m.m, no_error, policy, &r);
  const double dropped =
      double(r.triangles_back_face) / double(cm.triangle_count());
  // From distance d a sphere of radius r shows the cap cos(a) = r / d, the
  // fraction (1 - r / d) / 2 = 0.3875 of its area: 0.6125 faces away. The
  // node cones give up some near the silhouette, and the UV sphere's
  // triangles are not of equal area, hence the range.
  EXPECT_GT(dropped, 0.45);
  EXPECT_LT(dropped, 0.64);
  EXPECT_GT(r.nodes_back_face, 0u);
  EXPECT_EQ(r.triangles_frustum, 0u);
  Checked checked;
  CheckView(mesh, tree, cm, m.m, policy, &checked);

  // Culling both faces drops everything at the root; front faces: the rest.
  policy.face = CullFaceMode::kFrontAndBack;
  CullNodes(cm, tree, m.m, no_error, policy, &r);
  EXPECT_EQ(r.triangles_kept, 0u);
  EXPECT_EQ(r.nodes_back_face, uint64_t(tree.nodes.size()));
  policy.face = CullFaceMode::kFront;
  CullNodes(cm, tree, m.m, no_error, policy, &r);
  EXPECT_GT(double(r.triangles_back_face) / double(cm.triangle_count()), 0.2);
  EXPECT_LT(double(r.triangles_back_face) / double(cm.triangle_count()),
            0.3875 + 0.03);
  CheckView(mesh, tree, cm, m.m, policy, &checked);
}

TEST(NodeCulling, NodeStraddlingAPlaneIsKept) {
  // One triangle from inside the view to far beyond its right plane, and
  // one wholly beyond it: only the second may go, whatever the tree.
  const float positions[] = {0,    0,    -0.5f, 0.9f, 0,    -0.5f,
                             0.9f, 0.1f, -0.5f, 0.8f, 0.5f, -0.5f,
                             0.9f, 0.5f, -0.5f, 0.9f, 0.6f, -0.5f};
  const uint32_t indices[] = {0, 1, 2, 3, 4, 5};
  const BoundingCube cube{{0, 0, 0}, 1.0};
  for (uint32_t leaf : {1u, 2u, 6u}) {
    const Octree tree = BuildOctree(positions, 3, 6, cube, leaf);
    const CullingMesh cm =
        BuildCullingMesh(tree, positions, 3, cube, indices, 6);
    // Orthographic-like: x in [-0.3, 0.3] is inside (w = 1).
    Mat m;
    m.m[0] = 1 / 0.3;
    m.m[5] = 1;
    m.m[10] = 1;
    NodeCullingPolicy policy;
    policy.frustum = true;
    CullResult r;
    const double no_error[4] = {0, 0, 0, 0};
    CullNodes(cm, tree, m.m, no_error, policy, &r);
    EXPECT_TRUE(r.KeepsTriangle(cm, 0)) << "leaf size " << leaf;
    for (uint32_t v : {0u, 1u, 2u})
      EXPECT_TRUE(r.KeepsVertex(cm, tree.inverse[v]));
    if (tree.nodes.size() == 1) {
      // One leaf holds both: it straddles the plane, so both stay.
      EXPECT_TRUE(r.KeepsTriangle(cm, 1)) << "leaf size " << leaf;
      continue;
    }
    EXPECT_FALSE(r.KeepsTriangle(cm, 1)) << "leaf size " << leaf;
    for (uint32_t v : {3u, 4u, 5u})
      EXPECT_FALSE(r.KeepsVertex(cm, tree.inverse[v]));
    // The chip's error bound widens the plane: the second triangle is at
    // least x - w = 0.8 / 0.3 - 1 = 1.67 beyond it, kept when the error on
    // x plus that on w is larger.
    const double large_error[4] = {1, 1, 1, 1};
    CullNodes(cm, tree, m.m, large_error, policy, &r);
    EXPECT_TRUE(r.KeepsTriangle(cm, 1)) << "leaf size " << leaf;
  }
}

TEST(NodeCulling, DegenerateTrianglesFollowGlForEachFace) {
  // A degenerate triangle (a = 0 in every view) is a back face for GL
  // (front needs a > 0): culled with kBack, never with kFront.
  const float positions[] = {0, 0, 0, 0.1f, 0, 0, 0.2f, 0, 0};
  const uint32_t indices[] = {0, 1, 2};
  const BoundingCube cube{{0, 0, 0}, 1.0};
  const Octree tree = BuildOctree(positions, 3, 3, cube, 4);
  const CullingMesh cm = BuildCullingMesh(tree, positions, 3, cube, indices, 3);
  ASSERT_TRUE(cm.nodes[0].has_degenerate);
  const Mat m =
      Frustum(-1, 1, -1, 1, 1, 10) * testing_matrices::Translate(0, 0, -3);
  const double no_error[4] = {0, 0, 0, 0};
  NodeCullingPolicy policy;
  policy.back_face = true;
  CullResult r;
  CullNodes(cm, tree, m.m, no_error, policy, &r);
  EXPECT_EQ(r.triangles_kept, 1u) << "no normal cone: nothing known about it";
  policy.face = CullFaceMode::kFront;
  CullNodes(cm, tree, m.m, no_error, policy, &r);
  EXPECT_EQ(r.triangles_kept, 1u);
}

TEST(NodeCulling, ClipErrorBoundIsThreeLsbPerRow) {
  const Mat m =
      Frustum(-1, 1, -1, 1, 1, 10) * testing_matrices::Translate(0, 0, -3);
  double e10[4], e20[4];
  ClipErrorBound(m.m, 10, e10);
  ClipErrorBound(m.m, 20, e20);
  for (int r = 0; r < 4; ++r) {
    EXPECT_GT(e10[r], 0);
    // Ten more bits, 2^10 times smaller (same row exponents here).
    EXPECT_DOUBLE_EQ(e10[r], e20[r] * 1024);
  }
}

}  // namespace
}  // namespace vpsim
