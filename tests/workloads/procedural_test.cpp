// Procedural scenes: deterministic for a seed, counts as the header states
// them (from thousands to millions of triangles), valid meshes (indices in
// range, unit normals on the outward side of their triangles), parameters
// out of range refused with their names.
#include "workloads/procedural.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace vpsim {
namespace {

bool SameBits(const ProceduralScene& a, const ProceduralScene& b) {
  if (a.meshes.size() != b.meshes.size() ||
      a.instances.size() != b.instances.size()) {
    return false;
  }
  for (size_t m = 0; m < a.meshes.size(); ++m) {
    const Mesh& x = a.meshes[m];
    const Mesh& y = b.meshes[m];
    if (x.positions.size() != y.positions.size() || x.indices != y.indices ||
        std::memcmp(x.positions.data(), y.positions.data(),
                    x.positions.size() * 4) != 0 ||
        std::memcmp(x.normals.data(), y.normals.data(), x.normals.size() * 4) !=
            0) {
      return false;
    }
  }
  for (size_t i = 0; i < a.instances.size(); ++i) {
    if (a.instances[i].mesh != b.instances[i].mesh ||
        std::memcmp(a.instances[i].model.data(), b.instances[i].model.data(),
                    sizeof(double) * 16) != 0) {
      return false;
    }
  }
  return true;
}

// Indices in range; normals unit (float rounding: 1e-6) and, for each
// triangle with a non-negligible area, on the same side as its geometric
// normal at every corner (an inverted winding or normal fails).
void ExpectValidMeshes(const ProceduralScene& scene) {
  for (const Mesh& mesh : scene.meshes) {
    SCOPED_TRACE(mesh.source);
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    ASSERT_EQ(mesh.indices.size() % 3, 0u);
    ASSERT_GT(mesh.triangle_count(), 0u);
    for (uint32_t i : mesh.indices) ASSERT_LT(i, mesh.vertex_count());
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
      const float* n = &mesh.normals[3 * v];
      ASSERT_NEAR(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0,
                  1e-6);
    }
    size_t inverted = 0;
    for (size_t t = 0; t < mesh.indices.size(); t += 3) {
      const float* p[3];
      for (int k = 0; k < 3; ++k)
        p[k] = &mesh.positions[3 * mesh.indices[t + k]];
      const double e1[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1],
                            p[1][2] - p[0][2]};
      const double e2[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1],
                            p[2][2] - p[0][2]};
      const double c[3] = {e1[1] * e2[2] - e1[2] * e2[1],
                           e1[2] * e2[0] - e1[0] * e2[2],
                           e1[0] * e2[1] - e1[1] * e2[0]};
      const double length = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
      if (length < 1e-9) continue;
      for (int k = 0; k < 3; ++k) {
        const float* n = &mesh.normals[3 * mesh.indices[t + k]];
        if ((n[0] * c[0] + n[1] * c[1] + n[2] * c[2]) / length <= 0) ++inverted;
      }
    }
    EXPECT_EQ(inverted, 0u);
  }
}

TEST(ProceduralTest, TerrainCountsDeterminismAndNormals) {
  TerrainParams p;
  p.cells = 40;
  p.seed = 9;
  ASSERT_TRUE(Validate(p).ok());
  const ProceduralScene a = GenerateTerrain(p);
  ASSERT_EQ(a.meshes.size(), 1u);
  EXPECT_EQ(a.meshes[0].triangle_count(), TerrainTriangles(p));
  EXPECT_EQ(a.meshes[0].triangle_count(), 2u * 40 * 40);
  EXPECT_EQ(a.meshes[0].vertex_count(), 41u * 41);
  EXPECT_EQ(a.drawn_triangles(), 3200u);
  ExpectValidMeshes(a);
  EXPECT_TRUE(SameBits(a, GenerateTerrain(p)));
  p.seed = 10;
  EXPECT_FALSE(SameBits(a, GenerateTerrain(p)));
  // Heights within +-height/2 (the octaves' amplitudes are normalised).
  for (size_t v = 0; v < a.meshes[0].vertex_count(); ++v) {
    EXPECT_LE(std::fabs(a.meshes[0].positions[3 * v + 1]),
              0.5 * p.height + 1e-6);
  }
}

TEST(ProceduralTest, AssemblyCountsDeterminismAndNormals) {
  AssemblyParams p;
  p.parts = 200;
  p.part_types = 8;
  p.segments = 12;
  ASSERT_TRUE(Validate(p).ok());
  const ProceduralScene a = GenerateAssembly(p);
  EXPECT_EQ(a.meshes.size(), 8u);
  EXPECT_EQ(a.instances.size(), 200u);
  EXPECT_LE(a.drawn_triangles(), AssemblyTriangles(p));  // the bound
  EXPECT_GT(a.drawn_triangles(), 200u * 16);             // a box, the least
  ExpectValidMeshes(a);
  EXPECT_TRUE(SameBits(a, GenerateAssembly(p)));
  p.seed = 2;
  EXPECT_FALSE(SameBits(a, GenerateAssembly(p)));
}

TEST(ProceduralTest, MoleculeCountsDeterminismAndNormals) {
  MoleculeParams p;
  p.atoms = 300;
  p.segments = 10;
  ASSERT_TRUE(Validate(p).ok());
  const ProceduralScene a = GenerateMolecule(p);
  ASSERT_EQ(a.meshes.size(), 1u);
  EXPECT_EQ(a.meshes[0].triangle_count(), 2u * 10 * 4);
  EXPECT_EQ(a.drawn_triangles(), MoleculeTriangles(p));
  ExpectValidMeshes(a);
  // Consecutive atoms are a bond apart (translation column; the walk's
  // direction is normalised each step: 1e-12 relative).
  for (size_t i = 1; i < a.instances.size(); ++i) {
    const auto& x = a.instances[i - 1].model;
    const auto& y = a.instances[i].model;
    EXPECT_NEAR(std::hypot(y[12] - x[12], y[13] - x[13], y[14] - x[14]),
                p.bond_length, 1e-12);
  }
  EXPECT_TRUE(SameBits(a, GenerateMolecule(p)));
}

// From thousands to millions: the 1 M-triangle terrain the scale
// measurement uses, generated (about 0.2 s; a few under the sanitizers).
TEST(ProceduralTest, AMillionTriangleTerrain) {
  TerrainParams p;
  p.cells = 708;
  ASSERT_TRUE(Validate(p).ok());
  EXPECT_EQ(TerrainTriangles(p), 1002528u);
  const ProceduralScene a = GenerateTerrain(p);
  EXPECT_EQ(a.meshes[0].triangle_count(), 1002528u);
  MoleculeParams m;
  m.atoms = 4500;
  m.segments = 16;
  EXPECT_EQ(MoleculeTriangles(m), 1008000u);
}

TEST(ProceduralTest, ValidateNamesTheParameter) {
  TerrainParams t;
  t.roughness = 0;
  EXPECT_TRUE(Validate(t).message().starts_with("roughness 0: expected"));
  t = TerrainParams();
  t.cells = 5793;
  EXPECT_TRUE(Validate(t).message().starts_with("cells 5793"));
  AssemblyParams a;
  a.spacing = std::nan("");
  EXPECT_TRUE(Validate(a).message().starts_with("spacing nan"));
  a = AssemblyParams();
  a.parts = 1000000;
  a.segments = 1024;
  EXPECT_NE(Validate(a).message().find("above the limit of 67108864"),
            std::string::npos)
      << Validate(a).message();
  MoleculeParams m;
  m.segments = 2;
  EXPECT_TRUE(Validate(m).message().starts_with("segments 2"));
}

}  // namespace
}  // namespace vpsim
