// The .vtp export (viz/frame_export.h) read back with VTK's own reader: the
// mesh, its triangles and every documented array, value for value.
#include "viz/frame_export.h"

#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/viz/viz_test_util.h"

namespace vpsim {
namespace {

using testing_viz::BundledBunny;
using testing_viz::SmallRun;
using testing_viz::TempPath;

void ExpectSameValues(vtkDataArray* array, const char* name, size_t n,
                      double (*expected)(const viz::FrameVertexData&, size_t),
                      const viz::FrameVertexData& d) {
  ASSERT_NE(array, nullptr) << "no array " << name;
  ASSERT_EQ(array->GetNumberOfTuples(), vtkIdType(n)) << name;
  ASSERT_EQ(array->GetNumberOfComponents(), 1) << name;
  for (size_t i = 0; i < n; ++i) {
    const double want = expected(d, i), got = array->GetTuple1(vtkIdType(i));
    if (std::isnan(want)) {
      ASSERT_TRUE(std::isnan(got)) << name << "[" << i << "]";
    } else {
      ASSERT_EQ(got, want) << name << "[" << i << "]";
    }
  }
}

TEST(FrameExport, VtpReadsBackWithEveryArray) {
  RunOptions o = SmallRun();
  o.cull = "all";
  o.cull_even_if_costlier = true;
  o.fov_degrees = 20;
  o.distance_scale = 0.3;
  RunResult r;
  ASSERT_TRUE(vpsim::Run(o, &r).ok());
  const Mesh mesh = BundledBunny();
  const viz::FrameVertexData& d = r.vertex_data;
  const std::string path = TempPath("frame.vtp");
  const viz::MeshView view{mesh.positions.data(), mesh.vertex_count(),
                           mesh.indices.data(), mesh.indices.size()};
  const Status s = viz::WriteFrameVtp(view, d, path);
  ASSERT_TRUE(s.ok()) << s.message();

  // Binary appended, raw (not base64), as documented.
  {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("format=\"appended\""), std::string::npos);
    EXPECT_NE(text.str().find("encoding=\"raw\""), std::string::npos);
  }

  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  const size_t n = mesh.vertex_count();
  ASSERT_EQ(poly->GetNumberOfPoints(), vtkIdType(n));
  ASSERT_EQ(poly->GetNumberOfPolys(), vtkIdType(mesh.triangle_count()));
  for (size_t i = 0; i < n; ++i) {
    double p[3];
    poly->GetPoint(vtkIdType(i), p);
    for (int a = 0; a < 3; ++a)
      ASSERT_EQ(p[a], double(mesh.positions[3 * i + a]));
  }
  vtkCellArray* polys = poly->GetPolys();
  vtkNew<vtkIdList> ids;
  polys->InitTraversal();
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    ASSERT_TRUE(polys->GetNextCell(ids));
    ASSERT_EQ(ids->GetNumberOfIds(), 3);
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(ids->GetId(k), vtkIdType(mesh.indices[3 * t + k]));
  }
  vtkPointData* pd = poly->GetPointData();
  ExpectSameValues(
      pd->GetArray("bits"), "bits", n,
      [](const viz::FrameVertexData& f, size_t i) { return double(f.bits[i]); },
      d);
  ExpectSameValues(
      pd->GetArray("planned_bits"), "planned_bits", n,
      [](const viz::FrameVertexData& f, size_t i) {
        return double(f.planned_bits[i]);
      },
      d);
  ExpectSameValues(
      pd->GetArray("error_px"), "error_px", n,
      [](const viz::FrameVertexData& f, size_t i) {
        return double(f.error_px[i]);
      },
      d);
  ExpectSameValues(
      pd->GetArray("culled"), "culled", n,
      [](const viz::FrameVertexData& f, size_t i) {
        return f.cull_reason[i] != 0 ? 1.0 : 0.0;
      },
      d);
  ExpectSameValues(
      pd->GetArray("cull_reason"), "cull_reason", n,
      [](const viz::FrameVertexData& f, size_t i) {
        return double(f.cull_reason[i]);
      },
      d);
  ExpectSameValues(
      pd->GetArray("octree_level"), "octree_level", n,
      [](const viz::FrameVertexData& f, size_t i) {
        return double(f.octree_level[i]);
      },
      d);
  // The run had every reason but "unreferenced" as a real case.
  int reasons[5] = {};
  for (uint8_t c : d.cull_reason) ++reasons[c];
  EXPECT_GT(reasons[0], 0);
  EXPECT_GT(reasons[1], 0);
  EXPECT_GT(reasons[2], 0);
  EXPECT_GT(reasons[3], 0);
}

// A scene's vertex frame: every draw's mesh one after another in world
// coordinates, each with its own slice of the chip's output and its own plan.
TEST(FrameExport, SceneVtpHoldsEveryDraw) {
  RunOptions o;
  o.scene = std::string(VPSIM_SOURCE_DIR) + "/tests/golden/scene_small.yaml";
  o.mode = "view-dependent";
  o.vtp_frame = 1;
  o.out_dir = TempPath("scene_vtp");
  o.quiet = true;
  o.flags_given = {"--mode", "--vtp-frame", "--out"};
  std::filesystem::create_directories(o.out_dir);
  RunResult r;
  const Status s = vpsim::Run(o, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(r.vertex_frame, 1);
  const viz::FrameVertexData& d = r.vertex_data;
  ASSERT_EQ(d.size(), r.vertices);
  size_t sent = 0, planned_per_node = 0;
  for (size_t i = 0; i < d.size(); ++i) {
    if (!std::isnan(d.bits[i])) ++sent;
    if (d.octree_level[i] >= 0) ++planned_per_node;
    if (std::isfinite(d.error_px[i])) {
      EXPECT_LE(d.error_px[i], 1.0f) << i;  // the scene's tolerance
    }
  }
  // Every vertex the chip transformed is in the picture once.
  EXPECT_EQ(sent, r.frames[1].stats.vertices);
  EXPECT_GT(planned_per_node, 0u);

  const std::string path = o.out_dir + "/frame_1.vtp";
  ASSERT_EQ(r.viz_files, std::vector<std::string>{path});
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  ASSERT_EQ(poly->GetNumberOfPoints(), vtkIdType(d.size()));
  EXPECT_EQ(poly->GetNumberOfPolys(), vtkIdType(r.triangles));
  ExpectSameValues(
      poly->GetPointData()->GetArray("bits"), "bits", d.size(),
      [](const viz::FrameVertexData& f, size_t i) { return double(f.bits[i]); },
      d);
}

TEST(FrameExport, SceneVertexFrameOptionsAreChecked) {
  RunOptions o;
  o.scene = std::string(VPSIM_SOURCE_DIR) + "/tests/golden/scene_small.yaml";
  o.vtp_frame = 3;  // the scene has frames 0..2
  o.out_dir = "";
  o.quiet = true;
  o.flags_given = {"--vtp-frame"};
  RunResult r;
  Status s = vpsim::Run(o, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "vpsim run: --vtp-frame 3: the scene runs frames 0..2");
  const char* fitted[] = {"run", "--fidelity", "fitted", "--model", "fit.json",
                          "--picture-frame", "0"};
  RunOptions parsed;
  bool help = false;
  s = ParseRunOptions(7, fitted, &parsed, &help);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--picture-frame needs the output vertices"),
            std::string::npos)
      << s.message();
}

TEST(FrameExport, BadInputIsAnErrorNamingIt) {
  const Mesh mesh = BundledBunny();
  viz::FrameVertexData d;
  viz::MeshView view{mesh.positions.data(), mesh.vertex_count(),
                     mesh.indices.data(), mesh.indices.size()};
  Status s = viz::WriteFrameVtp(view, d, TempPath("bad.vtp"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("frame data has 0 vertices, the mesh " +
                             std::to_string(mesh.vertex_count())),
            std::string::npos)
      << s.message();
  RunResult r;
  ASSERT_TRUE(vpsim::Run(SmallRun(), &r).ok());
  view.index_count = 4;
  s = viz::WriteFrameVtp(view, r.vertex_data, TempPath("bad.vtp"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("4 indices is not a whole number of triangles"),
            std::string::npos)
      << s.message();
  view.index_count = mesh.indices.size();
  std::vector<uint32_t> indices(mesh.indices);
  indices[7] = uint32_t(mesh.vertex_count());
  view.indices = indices.data();
  s = viz::WriteFrameVtp(view, r.vertex_data, TempPath("bad.vtp"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(
      s.message().find("index 7 is " + std::to_string(mesh.vertex_count())),
      std::string::npos)
      << s.message();
  view.indices = mesh.indices.data();
  s = viz::WriteFrameVtp(view, r.vertex_data, "/nonexistent-folder/frame.vtp");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent-folder/frame.vtp"),
            std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace vpsim
