// The screen-accuracy guarantee through the whole API, for uniform and
// view-dependent precision: over random views of real meshes, every vertex
// the chip keeps lies within the requested tolerance of the double-precision
// reference (Euclidean, window x and y). The views include the camera close to
// and inside the bounding box, vertices at the near plane, far/near up to 10^4,
// objects tiny and larger than the screen, off-centre views, non-uniform
// scaling and sub-pixel tolerances.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "analysis/error_metrics.h"
#include "analysis/reference_pipeline.h"
#include "tests/e2e/e2e_test_util.h"
#include "vpsim/vp.h"
#include "workloads/camera_path.h"
#include "workloads/mesh_loader.h"

namespace vpsim {
namespace {

struct GuaranteeCase {
  std::string name;
  std::string path;
  VPenum mode;
  int views;
  bool spatial = false;  // VP_SPATIAL_COHERENCE (§5.1)
  bool temporal =
      false;  // VP_TEMPORAL_COHERENCE (§5.2; with spatial, the combined form)
};

// gtest prints a parameter it cannot print as bytes: the case's name instead.
void PrintTo(const GuaranteeCase& c, std::ostream* os) { *os << c.name; }

std::string CaseName(const testing::TestParamInfo<GuaranteeCase>& param_info) {
  return param_info.param.name;
}

// The last frame's statistic group.name (0 if absent).
double LastFrameStat(const std::string& group, const std::string& name) {
  for (VPuint i = 0; i < vpGetStatCount(); ++i) {
    VPstatinfo info;
    vpGetStat(i, &info);
    if (group == info.group && name == info.name) return info.value;
  }
  return 0;
}

class GuaranteeTest : public testing::TestWithParam<GuaranteeCase> {};

TEST_P(GuaranteeTest, EveryKeptVertexWithinTolerance) {
  const GuaranteeCase& param = GetParam();
  if (!std::filesystem::exists(param.path)) GTEST_SKIP() << param.path << " not present";
  Mesh mesh;
  const Status loaded = LoadMesh(param.path, &mesh);
  ASSERT_TRUE(loaded.ok()) << loaded.message();

  VPcontext* context = e2e_test::CreateMeshContext(mesh);
  vpHint(VP_PRECISION_MODE, param.mode);
  vpPrecisioni(VP_SPATIAL_COHERENCE, param.spatial ? 1 : 0);
  vpPrecisioni(VP_TEMPORAL_COHERENCE, param.temporal ? 1 : 0);
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  VPint mode = 0;
  vpGetIntegerv(VP_PRECISION_MODE, &mode);
  EXPECT_EQ(VPenum(mode), param.mode);

  double center[3];
  const double radius = BoundingRadius(mesh, center);
  std::mt19937_64 rng(0x5eed + uint64_t(param.views));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double tolerances[] = {1.0, 0.5, 0.25, 1.0 / 16, 2.0};
  const int sizes[][2] = {{1024, 1024}, {640, 480}, {333, 777}, {4096, 2048}, {64, 64}};

  analysis::ReferencePipeline reference;
  std::vector<analysis::WindowVertex> ref_out;
  std::vector<VPoutputvertex> chip_out;
  std::vector<analysis::ChipVertex> aligned;
  uint64_t compared = 0, violations = 0;
  double worst_ratio = 0;
  // Vertices the planner sent as their node's centre (§5.1 LIMIT, spatial
  // modes).
  double limit_vertices = 0;
  for (int view = 0; view < param.views; ++view) {
    const double tol = tolerances[view % 5];
    const int* size = sizes[(view / 5) % 5];
    vpPrecisionf(VP_SCREEN_TOLERANCE, float(tol));
    // Distances from inside the bounding box (0.3 r) to tiny (300 r).
    const double distance = radius * std::exp(std::log(0.3) + unit(rng) * std::log(1000.0));
    const double far_over_near = std::exp(unit(rng) * std::log(1e4)) + 1.01;
    // Near plane anywhere from "cuts through the object" to "just in front".
    const double near_plane =
        std::max(distance * 1e-3, (distance - radius * (2 * unit(rng) - 0.5)) * unit(rng));
    const double far_plane = near_plane * far_over_near;
    const double fov = (10 + 100 * unit(rng)) * M_PI / 180;
    const double top = near_plane * std::tan(fov / 2);
    const double right = top * size[0] / size[1];
    // Off-centre: the frustum shifted by up to its own width.
    const double shift_x = (2 * unit(rng) - 1) * right, shift_y = (2 * unit(rng) - 1) * top;
    const CameraPose pose = OrbitPose(center, distance, (unit(rng) - 0.5) * 2.8,
                                      int(rng() % 360), 360);
    // gluLookAt, then a non-uniform scale about the centre.
    double look[16];
    LookAt(pose, look);
    const double sx = std::exp((unit(rng) - 0.5) * 2), sy = std::exp((unit(rng) - 0.5) * 2),
                 sz = std::exp((unit(rng) - 0.5) * 2);

    vpViewport(0, 0, size[0], size[1]);
    vpMatrixMode(VP_PROJECTION);
    vpLoadIdentity();
    vpFrustum(-right + shift_x, right + shift_x, -top + shift_y, top + shift_y, near_plane,
              far_plane);
    vpMatrixMode(VP_MODELVIEW);
    vpLoadMatrixd(look);
    vpTranslated(center[0], center[1], center[2]);
    vpScaled(sx, sy, sz);
    vpTranslated(-center[0], -center[1], -center[2]);
    reference.Viewport(0, 0, size[0], size[1]);
    reference.MatrixMode(analysis::MatrixStack::kProjection);
    reference.LoadIdentity();
    reference.Frustum(-right + shift_x, right + shift_x, -top + shift_y, top + shift_y,
                      near_plane, far_plane);
    reference.MatrixMode(analysis::MatrixStack::kModelview);
    reference.LoadMatrix(look);
    reference.Translate(center[0], center[1], center[2]);
    reference.Scale(sx, sy, sz);
    reference.Translate(-center[0], -center[1], -center[2]);

    vpDrawElements(VP_TRIANGLES, VPsizei(mesh.indices.size()), VP_UNSIGNED_INT, nullptr);
    vpSwapBuffers();
    ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
    limit_vertices += LastFrameStat("driver", "limit_vertices");

    reference.Transform(mesh.positions.data(), mesh.vertex_count(), &ref_out);
    const VPuint n = vpGetOutputVertexCount();
    chip_out.resize(n);
    vpReadOutputVertices(0, n, chip_out.data());
    aligned.assign(mesh.vertex_count(), analysis::ChipVertex{0, 0, 0, 0, true});
    for (const VPoutputvertex& v : chip_out) aligned[v.vertex] = {v.x, v.y, v.z, v.w, v.clipped != 0};
    const analysis::ScreenError e = analysis::CompareScreen(
        ref_out, aligned.data(), aligned.size(), size[0], size[1], 0, 1, tol);
    compared += e.compared;
    violations += e.over_tolerance;
    worst_ratio = std::max(worst_ratio, e.max_px / tol);
    EXPECT_EQ(e.over_tolerance, 0u)
        << "view " << view << ": max " << e.max_px << " px at tolerance " << tol
        << ", distance/radius " << distance / radius << ", far/near " << far_over_near;
    EXPECT_EQ(e.clip_mismatches, 0u) << "view " << view;
  }
  vpDestroyContext(context);
  EXPECT_GT(compared, 0u);
  // The LIMIT must be exercised where it can be planned, or the guarantee
  // above says nothing about it.
  if (param.spatial) {
    EXPECT_GT(limit_vertices, 0)
        << "the planner sent no vertex as its node's centre";
  }
  RecordProperty("compared_vertices", std::to_string(compared));
  RecordProperty("worst_error_over_tolerance", std::to_string(worst_ratio));
  std::printf(
      "%s: %llu vertices compared over %d views, %llu violations, worst error "
      "%.3f "
      "of the tolerance, %.0f sent as their node's centre (LIMIT)\n",
      param.name.c_str(), (unsigned long long)compared, param.views,
      (unsigned long long)violations, worst_ratio, limit_vertices);
}

const std::string kBundled =
    std::string(VPSIM_SOURCE_DIR) + "/data/meshes/stanford_bunny_bun_zipper_res3.ply.xz";
const std::string kShared = VPSIM_SHARED_MESHES;

INSTANTIATE_TEST_SUITE_P(
    Meshes, GuaranteeTest,
    testing::Values(
        GuaranteeCase{"BundledBunnyUniform", kBundled, VP_UNIFORM_FIXED, 1000},
        GuaranteeCase{"BundledBunnyViewDependent", kBundled, VP_VIEW_DEPENDENT,
                      1000},
        GuaranteeCase{"SphereViewDependent",
                      kShared + "/odedstein_sphere.obj.xz", VP_VIEW_DEPENDENT,
                      1000},
        GuaranteeCase{"FandiskViewDependent", kShared + "/ajc_fandisk.obj.xz",
                      VP_VIEW_DEPENDENT, 1000},
        GuaranteeCase{"TeapotViewDependent", kShared + "/ajc_teapot.obj.xz",
                      VP_VIEW_DEPENDENT, 1000},
        GuaranteeCase{"BundledBunnySpatial", kBundled, VP_VIEW_DEPENDENT, 1000,
                      true},
        GuaranteeCase{"FandiskSpatial", kShared + "/ajc_fandisk.obj.xz",
                      VP_VIEW_DEPENDENT, 1000, true},
        // Random views one after another: the kept slots are redrawn by dM
        // where the bits and row exponents allow, else uploaded again.
        GuaranteeCase{"BundledBunnyTemporal", kBundled, VP_VIEW_DEPENDENT, 1000,
                      false, true},
        GuaranteeCase{"BundledBunnySpatioTemporal", kBundled, VP_VIEW_DEPENDENT,
                      1000, true, true}),
    CaseName);

}  // namespace
}  // namespace vpsim
