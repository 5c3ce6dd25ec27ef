#include "workloads/mesh_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "workloads/mesh.h"

namespace vpsim {
namespace {

namespace fs = std::filesystem;

std::string SharedMesh(const std::string& name) {
  return std::string(VPSIM_SHARED_MESHES) + "/" + name;
}

std::string BundledBunny() {
  return std::string(VPSIM_SOURCE_DIR) +
         "/data/meshes/stanford_bunny_bun_zipper_res3.ply.xz";
}

// The shared meshes sit beside the project (../shared/data/meshes); a checkout
// without them skips these tests and says why.
#define SKIP_WITHOUT_SHARED_MESHES()                                  \
  if (!fs::exists(VPSIM_SHARED_MESHES)) {                             \
    GTEST_SKIP() << VPSIM_SHARED_MESHES << " is not present";          \
  }

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Normalisation happens in double and rounds once to float per component, so
// the length is 1 within a few float ulps.
constexpr double kUnitTolerance = 4e-7;

void ExpectValidMesh(const Mesh& mesh) {
  ASSERT_EQ(mesh.positions.size(), 3 * mesh.vertex_count());
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  ASSERT_EQ(mesh.indices.size() % 3, 0u);
  for (const uint32_t index : mesh.indices) {
    ASSERT_LT(index, mesh.vertex_count());
  }
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    const float* p = &mesh.positions[3 * v];
    const float* n = &mesh.normals[3 * v];
    ASSERT_TRUE(std::isfinite(p[0]) && std::isfinite(p[1]) &&
                std::isfinite(p[2]))
        << "vertex " << v;
    ASSERT_TRUE(std::isfinite(n[0]) && std::isfinite(n[1]) &&
                std::isfinite(n[2]))
        << "vertex " << v;
    const double length = std::sqrt(double{n[0]} * n[0] + double{n[1]} * n[1] +
                                    double{n[2]} * n[2]);
    ASSERT_NEAR(length, 1.0, kUnitTolerance) << "vertex " << v;
  }
}

void ExpectPosition(const Mesh& mesh, size_t vertex, float x, float y,
                    float z) {
  ASSERT_LT(vertex, mesh.vertex_count());
  // The readers parse decimal text to float, as the expected literals are.
  EXPECT_EQ(mesh.positions[3 * vertex], x) << "vertex " << vertex;
  EXPECT_EQ(mesh.positions[3 * vertex + 1], y) << "vertex " << vertex;
  EXPECT_EQ(mesh.positions[3 * vertex + 2], z) << "vertex " << vertex;
}

std::array<uint32_t, 3> Triangle(const Mesh& mesh, size_t t) {
  return {mesh.indices[3 * t], mesh.indices[3 * t + 1],
          mesh.indices[3 * t + 2]};
}

// ---------------------------------------------------------------------------
// The shared test meshes.

TEST(MeshLoaderTest, LoadsStanfordBunnyAsciiPlyXz) {
  SKIP_WITHOUT_SHARED_MESHES();
  const std::string path = SharedMesh("stanford_bunny_bun_zipper.ply.xz");
  Mesh mesh;
  const Status status = LoadMesh(path, &mesh);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(mesh.vertex_count(), 35947u);
  EXPECT_EQ(mesh.triangle_count(), 69451u);
  EXPECT_EQ(mesh.source, path);
  EXPECT_EQ(mesh.file_normal_count, 0u);
  // bun_zipper keeps 1113 vertices that no face uses (cut away by zippering).
  EXPECT_EQ(mesh.unreferenced_vertex_count, 1113u);
  ExpectValidMesh(mesh);
  ExpectPosition(mesh, 0, -0.0378297f, 0.12794f, 0.00447467f);
  ExpectPosition(mesh, 1, -0.0447794f, 0.128887f, 0.00190497f);
  EXPECT_EQ(Triangle(mesh, 69450),
            (std::array<uint32_t, 3>{17277, 17346, 17345}));
  EXPECT_TRUE(mesh.warnings.empty()) << mesh.warnings;
}

TEST(MeshLoaderTest, LoadsSuzanneObjAndTriangulatesItsQuads) {
  SKIP_WITHOUT_SHARED_MESHES();
  Mesh mesh;
  const Status status = LoadMesh(SharedMesh("ajc_suzanne.obj.xz"), &mesh);
  ASSERT_TRUE(status.ok()) << status.message();
  // The 500 faces are not all quads: 468 quads and 32 triangles, so fan
  // triangulation gives 2 * 468 + 32 = 968 triangles, not 1000.
  EXPECT_EQ(mesh.vertex_count(), 507u);
  EXPECT_EQ(mesh.triangle_count(), 968u);
  EXPECT_EQ(mesh.file_normal_count, 507u);
  ExpectValidMesh(mesh);
  ExpectPosition(mesh, 0, -2.056562f, 1.415748f, 4.869517f);
  // "f 1//1 3//3 45//45 47//47": the quad's fan from its first corner.
  EXPECT_EQ(Triangle(mesh, 0), (std::array<uint32_t, 3>{0, 2, 44}));
  EXPECT_EQ(Triangle(mesh, 1), (std::array<uint32_t, 3>{0, 44, 46}));
  // Vertex 1 (OBJ "1//1") keeps the file's first "vn", normalised.
  const double vn[3] = {0.744549, -0.641131, 0.186007};
  const double length =
      std::sqrt(vn[0] * vn[0] + vn[1] * vn[1] + vn[2] * vn[2]);
  for (size_t axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(mesh.normals[axis], vn[axis] / length, 1e-6);
  }
}

TEST(MeshLoaderTest, LoadsGearsAsciiStlWithMergedCorners) {
  SKIP_WITHOUT_SHARED_MESHES();
  Mesh mesh;
  const Status status = LoadMesh(SharedMesh("pyvista_gears.stl.xz"), &mesh);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(mesh.triangle_count(), 19426u);
  // STL stores 3 corners per facet (58278); OpenMesh merges corners at equal
  // positions into 9723 vertices.
  EXPECT_EQ(mesh.vertex_count(), 9723u);
  EXPECT_EQ(mesh.file_normal_count,
            0u);  // facet normals are not vertex normals
  EXPECT_EQ(mesh.unreferenced_vertex_count, 0u);
  ExpectValidMesh(mesh);
  ExpectPosition(mesh, 0, -25.85f, 0.0f, 0.0f);
  ExpectPosition(mesh, 1, -25.799f, 1.62313f, 0.0f);
  ExpectPosition(mesh, 2, -25.799f, -1.62313f, 0.0f);
  EXPECT_EQ(Triangle(mesh, 0), (std::array<uint32_t, 3>{0, 1, 2}));
  // The second facet reuses corners 2 and 1.
  EXPECT_EQ(Triangle(mesh, 1)[0], 2u);
  EXPECT_EQ(Triangle(mesh, 1)[1], 1u);
  // Facet 0's normal in the file is (0, 0, -1); the computed vertex normal of
  // a vertex on that flat bottom agrees in sign.
  EXPECT_LT(mesh.normals[2], 0.0f);
}

TEST(MeshLoaderTest, LoadsLibiglBunnyOffXz) {
  SKIP_WITHOUT_SHARED_MESHES();
  Mesh mesh;
  const Status status = LoadMesh(SharedMesh("libigl_bunny.off.xz"), &mesh);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(mesh.vertex_count(), 3485u);
  EXPECT_EQ(mesh.triangle_count(), 6966u);
  EXPECT_EQ(mesh.unreferenced_vertex_count, 0u);
  ExpectValidMesh(mesh);
  ExpectPosition(mesh, 0, -0.0260146f, 0.112578f, 0.0363871f);
  EXPECT_EQ(Triangle(mesh, 6965), (std::array<uint32_t, 3>{3086, 3151, 3085}));
}

TEST(MeshLoaderTest, LoadsTheBundledDefaultMesh) {
  const std::string path = std::string(VPSIM_SOURCE_DIR) +
                           "/data/meshes/stanford_bunny_bun_zipper_res3.ply.xz";
  Mesh mesh;
  const Status status = LoadMesh(path, &mesh);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(mesh.vertex_count(), 1889u);
  EXPECT_EQ(mesh.triangle_count(), 3851u);
  EXPECT_EQ(mesh.unreferenced_vertex_count, 2u);
  ExpectValidMesh(mesh);
  ExpectPosition(mesh, 0, -0.0369122f, 0.127512f, 0.00276757f);
  // The bundled copy is byte-identical to the shared one.
  EXPECT_EQ(ReadBytes(path),
            ReadBytes(BundledBunny()));
}

TEST(MeshLoaderTest, ConcurrentLoadsAgree) {
  SKIP_WITHOUT_SHARED_MESHES();
  // OpenMesh's readers keep state in singletons; LoadMesh serialises them.
  std::vector<Mesh> meshes(4);
  std::vector<Status> statuses(4);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < meshes.size(); ++i) {
    threads.emplace_back([&, i] {
      statuses[i] = LoadMesh(
          SharedMesh(i % 2 == 0 ? "libigl_bunny.off.xz" : "ajc_suzanne.obj.xz"),
          &meshes[i]);
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (size_t i = 0; i < meshes.size(); ++i) {
    ASSERT_TRUE(statuses[i].ok()) << statuses[i].message();
    EXPECT_EQ(meshes[i].positions, meshes[i % 2].positions);
    EXPECT_EQ(meshes[i].indices, meshes[i % 2].indices);
  }
}

// ---------------------------------------------------------------------------
// Files the tests write.

class MeshFileTest : public testing::Test {
 protected:
  void SetUp() override {
    const testing::TestInfo* info =
        testing::UnitTest::GetInstance()->current_test_info();
    directory_ = fs::temp_directory_path() /
                 ("vpsim_workloads_test_" + std::to_string(::getpid()) + "_" +
                  info->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }

  std::string Write(const std::string& name, const std::string& bytes) {
    const std::string path = (directory_ / name).string();
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    EXPECT_TRUE(out.good()) << path;
    return path;
  }

  // Loads a file that must fail; returns the message after checking that it
  // names the file first and says something after it.
  std::string ExpectFailure(const std::string& path) {
    Mesh mesh;
    mesh.source = "untouched";
    const Status status = LoadMesh(path, &mesh);
    EXPECT_FALSE(status.ok()) << path;
    EXPECT_EQ(status.message().rfind(path + ": ", 0), 0u) << status.message();
    EXPECT_GT(status.message().size(), path.size() + 2) << status.message();
    EXPECT_EQ(mesh.source, "untouched") << "a failed load changed the mesh";
    return status.message();
  }

  fs::path directory_;
};

// A unit cube, faces wound counter-clockwise seen from outside.
constexpr float kCubeVertices[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0},
                                       {0, 1, 0}, {0, 0, 1}, {1, 0, 1},
                                       {1, 1, 1}, {0, 1, 1}};
constexpr int kCubeFaces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7},
                                   {0, 1, 5}, {0, 5, 4}, {2, 3, 7}, {2, 7, 6},
                                   {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};

std::string PlyHeader(const std::string& format, int vertices, int faces,
                      bool normals = false) {
  std::string header = "ply\nformat " + format + " 1.0\ncomment vpsim test\n";
  header += "element vertex " + std::to_string(vertices) +
            "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) {
    header += "property float nx\nproperty float ny\nproperty float nz\n";
  }
  header += "element face " + std::to_string(faces) +
            "\nproperty list uchar int vertex_indices\nend_header\n";
  return header;
}

template <typename T>
void Append(std::string* bytes, T value) {
  // Little-endian hosts only, which is what binary_little_endian means here.
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  bytes->append(raw, sizeof(T));
}

std::string BinaryCubePly() {
  std::string bytes = PlyHeader("binary_little_endian", 8, 12);
  for (const auto& v : kCubeVertices) {
    for (float x : v) Append(&bytes, x);
  }
  for (const auto& f : kCubeFaces) {
    Append(&bytes, uint8_t{3});
    for (int index : f) Append(&bytes, int32_t{index});
  }
  return bytes;
}

// The same cube with another byte order in the data.
std::string BigEndianCubePly() {
  std::string little = BinaryCubePly();
  const size_t header = PlyHeader("binary_little_endian", 8, 12).size();
  std::string bytes = PlyHeader("binary_big_endian", 8, 12);
  std::string data = little.substr(header);
  for (size_t v = 0; v < 8 * 3; ++v)
    std::reverse(&data[4 * v], &data[4 * v + 4]);
  for (size_t f = 0; f < 12; ++f) {
    for (size_t i = 0; i < 3; ++i) {
      char* index = &data[8 * 12 + 13 * f + 1 + 4 * i];
      std::reverse(index, index + 4);
    }
  }
  return bytes + data;
}

std::string BinaryCubeOff() {
  std::string bytes = "OFF BINARY\n";
  for (uint32_t count : {8u, 12u, 0u}) Append(&bytes, count);
  for (const auto& v : kCubeVertices) {
    for (float x : v) Append(&bytes, x);
  }
  for (const auto& f : kCubeFaces) {
    Append(&bytes, uint32_t{3});
    for (int index : f) Append(&bytes, static_cast<uint32_t>(index));
  }
  return bytes;
}

std::string BinaryCubeStl() {
  std::string bytes(80, ' ');
  Append(&bytes, uint32_t{12});
  for (const auto& f : kCubeFaces) {
    for (int i = 0; i < 3; ++i) Append(&bytes, 0.0f);  // facet normal, unused
    for (int corner : f) {
      for (float x : kCubeVertices[corner]) Append(&bytes, x);
    }
    Append(&bytes, uint16_t{0});
  }
  return bytes;
}

std::string AsciiCubeVertices(int count) {
  std::string text;
  for (int v = 0; v < count; ++v) {
    text += std::to_string(static_cast<int>(kCubeVertices[v][0])) + " " +
            std::to_string(static_cast<int>(kCubeVertices[v][1])) + " " +
            std::to_string(static_cast<int>(kCubeVertices[v][2])) + "\n";
  }
  return text;
}

std::string AsciiCubeFaces(int count, const std::string& prefix) {
  std::string text;
  for (int f = 0; f < count; ++f) {
    text += prefix + std::to_string(kCubeFaces[f][0]) + " " +
            std::to_string(kCubeFaces[f][1]) + " " +
            std::to_string(kCubeFaces[f][2]) + "\n";
  }
  return text;
}

std::string AsciiCubePly() {
  return PlyHeader("ascii", 8, 12) + AsciiCubeVertices(8) +
         AsciiCubeFaces(12, "3 ");
}

void ExpectCube(const Mesh& mesh) {
  ASSERT_EQ(mesh.vertex_count(), 8u);
  ASSERT_EQ(mesh.triangle_count(), 12u);
  ExpectValidMesh(mesh);
  for (size_t v = 0; v < 8; ++v) {
    ExpectPosition(mesh, v, kCubeVertices[v][0], kCubeVertices[v][1],
                   kCubeVertices[v][2]);
    // Outward winding gives outward area-weighted normals at the corners.
    double outward = 0.0;
    for (size_t axis = 0; axis < 3; ++axis) {
      outward +=
          (mesh.positions[3 * v + axis] - 0.5) * mesh.normals[3 * v + axis];
    }
    EXPECT_GT(outward, 0.0) << "vertex " << v;
  }
  for (size_t t = 0; t < 12; ++t) {
    EXPECT_EQ(Triangle(mesh, t), (std::array<uint32_t, 3>{
                                     static_cast<uint32_t>(kCubeFaces[t][0]),
                                     static_cast<uint32_t>(kCubeFaces[t][1]),
                                     static_cast<uint32_t>(kCubeFaces[t][2])}));
  }
}

TEST_F(MeshFileTest, LoadsBinaryPlyCube) {
  Mesh mesh;
  const Status status = LoadMesh(Write("cube.ply", BinaryCubePly()), &mesh);
  ASSERT_TRUE(status.ok()) << status.message();
  ExpectCube(mesh);
  EXPECT_EQ(mesh.file_normal_count, 0u);
}

TEST_F(MeshFileTest, AsciiAndBinaryPlyCubesAgree) {
  Mesh ascii;
  Mesh binary;
  const Status ascii_status = LoadMesh(Write("a.ply", AsciiCubePly()), &ascii);
  const Status binary_status =
      LoadMesh(Write("b.ply", BinaryCubePly()), &binary);
  ASSERT_TRUE(ascii_status.ok()) << ascii_status.message();
  ASSERT_TRUE(binary_status.ok()) << binary_status.message();
  ExpectCube(ascii);
  EXPECT_EQ(ascii.positions, binary.positions);
  EXPECT_EQ(ascii.normals, binary.normals);
  EXPECT_EQ(ascii.indices, binary.indices);
}

TEST_F(MeshFileTest, CubeCornerNormalIsTheAreaWeightedSum) {
  Mesh mesh;
  ASSERT_TRUE(LoadMesh(Write("cube.ply", AsciiCubePly()), &mesh).ok());
  // Vertex 6 = (1,1,1) is in triangles {4,5,6}, {4,6,7} (top, full face),
  // {2,7,6} (back, half), {1,2,6}, {1,6,5} (right, full): weights z 1, y 1/2,
  // x 1, so the normal is (1, 1/2, 1) / 1.5.
  EXPECT_NEAR(mesh.normals[18], 1.0 / 1.5, 1e-7);
  EXPECT_NEAR(mesh.normals[19], 0.5 / 1.5, 1e-7);
  EXPECT_NEAR(mesh.normals[20], 1.0 / 1.5, 1e-7);
}

TEST_F(MeshFileTest, UsesAndNormalisesFileNormals) {
  std::string text = PlyHeader("ascii", 4, 2, /*normals=*/true);
  // Non-unit normals in the file are normalised; a zero one is replaced by
  // the computed normal (+z for this square in the xy plane, wound
  // counter-clockwise).
  text += "0 0 0 0 0 2\n1 0 0 3 0 4\n1 1 0 0 0 0\n0 1 0 0 -1 0\n";
  text += "3 0 1 2\n3 0 2 3\n";
  Mesh mesh;
  const Status status = LoadMesh(Write("normals.ply", text), &mesh);
  ASSERT_TRUE(status.ok()) << status.message();
  ExpectValidMesh(mesh);
  EXPECT_EQ(mesh.file_normal_count, 3u);
  const std::vector<float> expected = {0, 0, 1, 0.6f, 0,  0.8f,
                                       0, 0, 1, 0,    -1, 0};
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(mesh.normals[i], expected[i], 1e-7) << i;
  }
}

TEST_F(MeshFileTest, ReadsNoffNormalsThroughTheTemporaryFile) {
  // OpenMesh's OFF stream reader ignores the header's N flag; reading NOFF
  // right proves the file path is taken.
  const std::string text =
      "NOFF\n3 1 0\n0 0 0 1 0 0\n1 0 0 0 1 0\n0 1 0 0 0 5\n3 0 1 2\n";
  const std::string path = Write("tri.off", text);
  // The copy goes to TMPDIR; point it here to see that it is removed.
  const char* old_tmpdir = std::getenv("TMPDIR");
  const std::string saved = old_tmpdir == nullptr ? "" : old_tmpdir;
  ::setenv("TMPDIR", directory_.c_str(), 1);
  Mesh mesh;
  const Status status = LoadMesh(path, &mesh);
  if (old_tmpdir == nullptr) {
    ::unsetenv("TMPDIR");
  } else {
    ::setenv("TMPDIR", saved.c_str(), 1);
  }
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(mesh.file_normal_count, 3u);
  const std::vector<float> expected = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_EQ(mesh.normals, expected);
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(directory_)) {
    left.push_back(entry.path().filename().string());
  }
  EXPECT_EQ(left, std::vector<std::string>{"tri.off"});
}

TEST_F(MeshFileTest, FanTriangulatesPolygonsAndKeepsUnusedVertices) {
  const std::string text =
      "# pentagon and an unused vertex\n"
      "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 2 0\nv -1 1 0\nv 5 5 5\n"
      "f 1 2 3 4 5\n";
  Mesh mesh;
  const Status status = LoadMesh(Write("pentagon.obj", text), &mesh);
  ASSERT_TRUE(status.ok()) << status.message();
  ExpectValidMesh(mesh);
  EXPECT_EQ(mesh.vertex_count(), 6u);
  ASSERT_EQ(mesh.triangle_count(), 3u);
  EXPECT_EQ(Triangle(mesh, 0), (std::array<uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(Triangle(mesh, 1), (std::array<uint32_t, 3>{0, 2, 3}));
  EXPECT_EQ(Triangle(mesh, 2), (std::array<uint32_t, 3>{0, 3, 4}));
  EXPECT_EQ(mesh.unreferenced_vertex_count, 1u);
  // The unused vertex gets the documented +z.
  EXPECT_EQ(mesh.normals[15], 0.0f);
  EXPECT_EQ(mesh.normals[16], 0.0f);
  EXPECT_EQ(mesh.normals[17], 1.0f);
}

TEST_F(MeshFileTest, KeepsOpenMeshWarningsOfAGoodFile) {
  // OpenMesh cannot find the material library: the mesh loads, and its
  // complaint is kept instead of printed.
  const std::string text =
      "mtllib vpsim_no_such_library.mtl\nusemtl skin\n"
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  testing::internal::CaptureStderr();
  Mesh mesh;
  const Status status = LoadMesh(Write("material.obj", text), &mesh);
  const std::string stderr_text = testing::internal::GetCapturedStderr();
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(mesh.triangle_count(), 1u);
  EXPECT_NE(mesh.warnings.find("vpsim_no_such_library.mtl"), std::string::npos)
      << mesh.warnings;
  EXPECT_EQ(stderr_text, "");
}

TEST_F(MeshFileTest, ObjNegativeIndicesCountBack) {
  const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n";
  Mesh mesh;
  const Status status = LoadMesh(Write("negative.obj", text), &mesh);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(Triangle(mesh, 0), (std::array<uint32_t, 3>{0, 1, 2}));
}

TEST_F(MeshFileTest, LoadsBinaryStl) {
  Mesh mesh;
  const Status status = LoadMesh(Write("cube.stl", BinaryCubeStl()), &mesh);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(mesh.triangle_count(), 12u);
  EXPECT_EQ(mesh.vertex_count(), 8u);  // 36 corners merged
  ExpectValidMesh(mesh);
}

TEST_F(MeshFileTest, LoadsBigEndianPlyAndBinaryOff) {
  Mesh big_endian;
  Status status = LoadMesh(Write("be.ply", BigEndianCubePly()), &big_endian);
  ASSERT_TRUE(status.ok()) << status.message();
  ExpectCube(big_endian);
  Mesh off;
  status = LoadMesh(Write("cube.off", BinaryCubeOff()), &off);
  ASSERT_TRUE(status.ok()) << status.message();
  ExpectCube(off);
}

TEST_F(MeshFileTest, ExtensionsAreCaseInsensitive) {
  Mesh mesh;
  const Status status = LoadMesh(Write("CUBE.PLY", AsciiCubePly()), &mesh);
  ASSERT_TRUE(status.ok()) << status.message();
  ExpectCube(mesh);
}

// ---------------------------------------------------------------------------
// Malformed input: an error naming the file and the reason, no crash.

TEST_F(MeshFileTest, RejectsNonexistentPath) {
  const std::string message =
      ExpectFailure((directory_ / "no_such_mesh.ply").string());
  EXPECT_NE(message.find("cannot open"), std::string::npos) << message;
  EXPECT_NE(message.find("No such file"), std::string::npos) << message;
}

TEST_F(MeshFileTest, RejectsDirectory) {
  fs::create_directories(directory_ / "dir.obj");
  const std::string message = ExpectFailure((directory_ / "dir.obj").string());
  EXPECT_NE(message.find("not a regular file"), std::string::npos) << message;
}

TEST_F(MeshFileTest, RejectsEmptyFiles) {
  for (const char* name :
       {"empty.ply", "empty.obj", "empty.off", "empty.stl"}) {
    const std::string message = ExpectFailure(Write(name, ""));
    EXPECT_NE(message.find("empty"), std::string::npos) << message;
  }
}

TEST_F(MeshFileTest, RejectsGarbageBytes) {
  std::mt19937 random(12345);
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(random() & 0xff);
  EXPECT_NE(ExpectFailure(Write("g.ply", garbage)).find("not a PLY file"),
            std::string::npos);
  EXPECT_NE(ExpectFailure(Write("g.off", garbage)).find("not an OFF file"),
            std::string::npos);
  EXPECT_NE(ExpectFailure(Write("g.stl", garbage)).find("neither an ASCII STL"),
            std::string::npos);
  EXPECT_NE(ExpectFailure(Write("g.obj", garbage)).find("no faces"),
            std::string::npos);
  EXPECT_NE(ExpectFailure(Write("g.ply.xz", garbage)).find("not in .xz format"),
            std::string::npos);
}

TEST_F(MeshFileTest, RejectsTruncatedAsciiPly) {
  // Header says 8 vertices; 5 are there and no faces.
  const std::string message = ExpectFailure(
      Write("short.ply", PlyHeader("ascii", 8, 12) + AsciiCubeVertices(5)));
  EXPECT_NE(message.find("declares 8 vertex elements"), std::string::npos)
      << message;
  EXPECT_NE(message.find("after 5"), std::string::npos) << message;
}

TEST_F(MeshFileTest, RejectsAsciiPlyWithMissingFaces) {
  const std::string message = ExpectFailure(Write(
      "short_faces.ply", PlyHeader("ascii", 8, 12) + AsciiCubeVertices(8) +
                             AsciiCubeFaces(7, "3 ")));
  EXPECT_NE(message.find("declares 12 face elements"), std::string::npos)
      << message;
  EXPECT_NE(message.find("after 7"), std::string::npos) << message;
}

TEST_F(MeshFileTest, RejectsBinaryPlyTruncatedInTheVertices) {
  const std::string cube = BinaryCubePly();
  const size_t header = PlyHeader("binary_little_endian", 8, 12).size();
  const std::string message =
      ExpectFailure(Write("short.ply", cube.substr(0, header + 40)));
  EXPECT_NE(message.find("truncated"), std::string::npos) << message;
}

TEST_F(MeshFileTest, RejectsBinaryPlyTruncatedInTheFaces) {
  // Enough bytes for the census's lower bound, too few for the faces: it is
  // OpenMesh that runs out, and its complaint reaches the message, not
  // stderr.
  const std::string cube = BinaryCubePly();
  const std::string path =
      Write("short_faces.ply", cube.substr(0, cube.size() - 30));
  testing::internal::CaptureStderr();
  const std::string message = ExpectFailure(path);
  const std::string stderr_text = testing::internal::GetCapturedStderr();
  EXPECT_NE(message.find("Unexpected end of file"), std::string::npos)
      << message;
  EXPECT_EQ(stderr_text, "");
}

TEST_F(MeshFileTest, RejectsBinaryPlyWithNonFiniteCoordinate) {
  std::string cube = BinaryCubePly();
  const size_t header = PlyHeader("binary_little_endian", 8, 12).size();
  const float nan = std::nanf("");
  std::memcpy(&cube[header + 6 * 12 + 4], &nan, sizeof(float));  // vertex 6 y
  const std::string message = ExpectFailure(Write("nan.ply", cube));
  EXPECT_NE(message.find("vertex 6 has a non-finite coordinate"),
            std::string::npos)
      << message;
}

TEST_F(MeshFileTest, RejectsBinaryPlyWithFaceIndexOutOfRange) {
  std::string cube = BinaryCubePly();
  const size_t header = PlyHeader("binary_little_endian", 8, 12).size();
  const int32_t bad = 9;
  std::memcpy(&cube[header + 8 * 12 + 3 * 13 + 1 + 4], &bad, sizeof(bad));
  const std::string message = ExpectFailure(Write("index.ply", cube));
  EXPECT_NE(message.find("face 3 references vertex 9"), std::string::npos)
      << message;
}

TEST_F(MeshFileTest, RejectsAsciiPlyWithNan) {
  std::string vertices = AsciiCubeVertices(8);
  vertices.replace(vertices.find("1 1 1"), 5, "1 nan 1");
  const std::string message =
      ExpectFailure(Write("nan.ply", PlyHeader("ascii", 8, 12) + vertices +
                                         AsciiCubeFaces(12, "3 ")));
  EXPECT_NE(message.find("line 17: vertex 6 has a non-finite value 'nan'"),
            std::string::npos)
      << message;
}

// OpenMesh's header loop spins on a version or count its operator>> cannot
// read (fuzz_mesh_loader, session 3: it ran out of memory writing the same
// warning). The census refuses both, by line, before OpenMesh sees them.
TEST_F(MeshFileTest, RejectsPlyVersionsOtherThanOnePointZero) {
  const std::string cube = AsciiCubePly();
  for (const std::string version : {"\xcf\xc9" "0", "2.0", "1.0e999", "nan",
                                    "1.0x"}) {
    std::string bytes = cube;
    bytes.replace(bytes.find("1.0"), 3, version);
    const std::string message = ExpectFailure(Write("version.ply", bytes));
    EXPECT_NE(message.find("line 2: unsupported PLY version '"),
              std::string::npos)
        << message;
  }
  Mesh mesh;
  std::string one = cube;
  one.replace(one.find("1.0"), 3, "1");
  EXPECT_TRUE(LoadMesh(Write("one.ply", one), &mesh).ok());
}

TEST_F(MeshFileTest, RejectsPlyElementCountsOverUint32) {
  std::string bytes = AsciiCubePly();
  bytes.replace(bytes.find("element vertex 8"), 16,
                "element vertex 4294967296");
  const std::string message = ExpectFailure(Write("count.ply", bytes));
  EXPECT_NE(message.find("line 4: element count '4294967296' is over 2^32"),
            std::string::npos)
      << message;
}

// Every input the fuzzer has found (fuzz/regressions/mesh_loader_*.bin,
// whose first byte picks the extension as in fuzz_mesh_loader.cpp) loads or
// fails with a message naming the file; none may hang, crash or exhaust
// memory (ctest's timeout and the ASan build catch those).
TEST_F(MeshFileTest, FuzzRegressionInputsFailCleanly) {
  static const char* const kExtensions[] = {".ply", ".obj", ".off", ".stl",
                                            ".ply.xz"};
  const fs::path folder = fs::path(VPSIM_SOURCE_DIR) / "fuzz" / "regressions";
  int inputs = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("mesh_loader_", 0) != 0) continue;
    const std::string bytes = ReadBytes(entry.path().string());
    ASSERT_FALSE(bytes.empty()) << name;
    const std::string path = Write(
        "input" + std::string(kExtensions[static_cast<uint8_t>(bytes[0]) % 5]),
        bytes.substr(1));
    SCOPED_TRACE(name);
    ExpectFailure(path);
    ++inputs;
  }
  EXPECT_GE(inputs, 1) << "no mesh_loader_* inputs in " << folder;
}

TEST_F(MeshFileTest, RejectsCorruptedXz) {
  std::string bytes =
      ReadBytes(BundledBunny());
  ASSERT_GT(bytes.size(), 1000u);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);
  const std::string message = ExpectFailure(Write("corrupt.ply.xz", bytes));
  EXPECT_NE(message.find("corrupt .xz data"), std::string::npos) << message;
  EXPECT_NE(message.find("at compressed byte"), std::string::npos) << message;
}

TEST_F(MeshFileTest, RejectsTruncatedXz) {
  const std::string bytes =
      ReadBytes(BundledBunny());
  const std::string message =
      ExpectFailure(Write("short.ply.xz", bytes.substr(0, bytes.size() / 2)));
  EXPECT_NE(message.find("truncated .xz data"), std::string::npos) << message;
}

TEST_F(MeshFileTest, RejectsUnknownExtensions) {
  for (const char* name : {"mesh.xyz", "mesh.ply.gz", "mesh", "mesh.xz"}) {
    const std::string message = ExpectFailure(Write(name, AsciiCubePly()));
    EXPECT_NE(message.find("unknown mesh format"), std::string::npos)
        << message;
  }
}

TEST_F(MeshFileTest, RejectsOffFaceIndexOutOfRange) {
  const std::string text =
      "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 7\n";
  const std::string message = ExpectFailure(Write("bad_index.off", text));
  EXPECT_NE(message.find("line 8: face 1 references vertex 7, but the file "
                         "has 4 vertices"),
            std::string::npos)
      << message;
}

TEST_F(MeshFileTest, RejectsTruncatedOff) {
  const std::string text = "OFF\n8 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  const std::string message = ExpectFailure(Write("short.off", text));
  EXPECT_NE(message.find("declares 8 vertices and 2 faces, but the file ends "
                         "after 4 vertices"),
            std::string::npos)
      << message;
}

TEST_F(MeshFileTest, RejectsObjNanCoordinate) {
  const std::string text = "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n";
  const std::string message = ExpectFailure(Write("nan.obj", text));
  EXPECT_NE(message.find("line 3: vertex 2 has a non-finite value 'nan'"),
            std::string::npos)
      << message;
}

TEST_F(MeshFileTest, RejectsObjProblemsOpenMeshWouldHide) {
  struct Case {
    const char* text;
    const char* reason;
  };
  const Case cases[] = {
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
       "line 4: face 0 references vertex 3, but the file has 3 vertices"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2 3\n", "face 0 uses vertex 1 twice"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "face 0 has 2 corners"},
      {"v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
       "line 1: vertex 0 needs 3 numbers"},
      {"v 0 0 0\nv 1 0 0\nv 0 1e999 0\nf 1 2 3\n", "non-finite value '1e999'"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 x 3\n", "'x' is not a vertex reference"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\n", "the file has no faces (3 vertices)"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn nan 0 1\nf 1//1 2//2 3//1\n",
       "line 5: normal 1 has a non-finite value 'nan'"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//2 3//1\n",
       "line 5: face 0: the normal reference in '2//2' is not one of the 1 "
       "normals"},
  };
  for (const Case& c : cases) {
    const std::string message = ExpectFailure(Write("case.obj", c.text));
    EXPECT_NE(message.find(c.reason), std::string::npos)
        << "expected '" << c.reason << "' in: " << message;
  }
}

TEST_F(MeshFileTest, RejectsStlProblems) {
  const std::string nan_text =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
      "vertex 0 inf 0\nendloop\nendfacet\nendsolid t\n";
  std::string message = ExpectFailure(Write("inf.stl", nan_text));
  EXPECT_NE(
      message.find("line 6: facet 0 corner 2: non-finite coordinate 'inf'"),
      std::string::npos)
      << message;
  const std::string degenerate =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
      "vertex 1 0 0\nendloop\nendfacet\nendsolid t\n";
  message = ExpectFailure(Write("degenerate.stl", degenerate));
  EXPECT_NE(message.find("facet 0 is degenerate"), std::string::npos)
      << message;
  // A binary STL one byte short is neither binary nor ASCII.
  std::string binary(80, ' ');
  Append(&binary, uint32_t{1});
  binary += std::string(49, '\0');
  message = ExpectFailure(Write("short.stl", binary));
  EXPECT_NE(message.find("declares 1 triangles, which take 134 bytes; the file "
                         "has 133"),
            std::string::npos)
      << message;
}

// Every prefix of a file, to check that a short file never crashes and,
// where the format declares its counts, always fails.
TEST_F(MeshFileTest, EveryTruncationFailsCleanly) {
  struct Case {
    const char* name;
    std::string bytes;
    // Prefixes at least this much shorter than the file must fail; text
    // files stay valid without their final newline.
    size_t always_fails_below;
  };
  const std::string ascii_off =
      "OFF\n8 12 0\n" + AsciiCubeVertices(8) + AsciiCubeFaces(12, "3 ");
  const Case cases[] = {
      {"cube.ply", BinaryCubePly(), 0}, {"cube_ascii.ply", AsciiCubePly(), 1},
      {"cube.off", BinaryCubeOff(), 0}, {"cube_ascii.off", ascii_off, 1},
      {"cube.stl", BinaryCubeStl(), 0},
  };
  for (const Case& c : cases) {
    for (size_t length = 0; length < c.bytes.size(); ++length) {
      Mesh mesh;
      const std::string path = Write(c.name, c.bytes.substr(0, length));
      const Status status = LoadMesh(path, &mesh);
      if (length + c.always_fails_below < c.bytes.size()) {
        EXPECT_FALSE(status.ok()) << c.name << " cut to " << length << " bytes";
      }
      if (!status.ok()) {
        EXPECT_EQ(status.message().rfind(path + ": ", 0), 0u)
            << status.message();
      }
    }
  }
  // OBJ declares nothing: a prefix may be a smaller valid mesh, but it must
  // not crash, and what loads must be valid.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";
  for (size_t length = 0; length < obj.size(); ++length) {
    Mesh mesh;
    if (LoadMesh(Write("square.obj", obj.substr(0, length)), &mesh).ok()) {
      ExpectValidMesh(mesh);
    }
  }
}

TEST_F(MeshFileTest, RejectsPlyHeaderProblems) {
  const std::string no_end = "ply\nformat ascii 1.0\nelement vertex 1\n";
  EXPECT_NE(ExpectFailure(Write("a.ply", no_end)).find("no end_header"),
            std::string::npos);
  const std::string bad_type =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n";
  EXPECT_NE(
      ExpectFailure(Write("b.ply", bad_type)).find("unknown property type"),
      std::string::npos);
  // A face count that would have OpenMesh loop two billion times over 100
  // bytes is refused up front.
  const std::string cube = BinaryCubePly();
  const std::string huge = PlyHeader("binary_little_endian", 8, 2000000000) +
                           cube.substr(cube.size() - 196);
  const std::string message = ExpectFailure(Write("c.ply", huge));
  EXPECT_NE(message.find("binary PLY data is truncated: the header declares "
                         "2000000000 face elements"),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace vpsim
