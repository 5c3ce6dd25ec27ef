// Temporal coherence (§5.2) does not drift: a 10,000-frame camera path over
// the bundled bunny with VP_TEMPORAL_COHERENCE, alone and with
// VP_SPATIAL_COHERENCE (the spatio-temporal form, whose slots keep centre +
// deltas and apply dM to both), every frame's kept vertices
// within the tolerance of the double-precision reference, the chip reusing
// its kept vertices on most frames, and the last frame bit for bit what a
// fresh context (which uploads everything: a plain transform) outputs for the
// same view. The chip updates exact integer sums by dM = M' - M of two
// quantised matrices, each quantised from its own frame's full-precision
// matrix (§7.2), so there is nothing to build up; the test checks it.
//
// Under AddressSanitizer (-DVPSIM_SANITIZE=ON) the path is 1,000 frames (the
// normal build runs the 10,000 the issue asks for; the arithmetic is the same).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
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

// The camera path is the same in both builds (one orbit per 10,000
// frames); the sanitizer build runs its first 1,000.
constexpr int kPathFrames = 10000;
#if defined(__SANITIZE_ADDRESS__)
constexpr int kFrames = 1000;
#else
constexpr int kFrames = kPathFrames;
#endif

struct Scene {
  Mesh mesh;
  double center[3];
  double radius = 0;
};

VPcontext* MakeContext(const Scene& s, bool spatial) {
  VPcontext* context = e2e_test::CreateMeshContext(s.mesh);
  vpViewport(0, 0, 1024, 1024);
  vpHint(VP_PRECISION_MODE, VP_VIEW_DEPENDENT);
  vpPrecisioni(VP_TEMPORAL_COHERENCE, 1);
  vpPrecisioni(VP_SPATIAL_COHERENCE, spatial ? 1 : 0);
  return context;
}

// One slow orbit over the whole path (0.036 degrees a frame at 10,000
// frames), with a slight dolly so that the distance changes too.
void View(const Scene& s, int frame, double projection[16], double look[16]) {
  const double distance = s.radius * (3.0 + 0.5 * std::sin(frame * 1e-3));
  const CameraPose pose = OrbitPose(s.center, distance, 0.3, frame, kPathFrames);
  LookAt(pose, look);
  // glFrustum(-t, t, -t, t, n, f): 60 degrees, far / near = 100.
  const double n = distance - s.radius, fa = 100 * n,
               t = n * std::tan(M_PI / 6);
  for (int i = 0; i < 16; ++i) projection[i] = 0;
  projection[0] = n / t;
  projection[5] = n / t;
  projection[10] = -(fa + n) / (fa - n);
  projection[11] = -1;
  projection[14] = -2 * fa * n / (fa - n);
}

std::vector<VPoutputvertex> DrawFrame(const Scene& s, const double p[16],
                                      const double look[16]) {
  vpMatrixMode(VP_PROJECTION);
  vpLoadMatrixd(p);
  vpMatrixMode(VP_MODELVIEW);
  vpLoadMatrixd(look);
  vpDrawElements(VP_TRIANGLES, VPsizei(s.mesh.indices.size()), VP_UNSIGNED_INT,
                 nullptr);
  vpSwapBuffers();
  std::vector<VPoutputvertex> out(vpGetOutputVertexCount());
  vpReadOutputVertices(0, VPuint(out.size()), out.data());
  return out;
}

double StatValue(const char* group, const char* name) {
  for (VPuint i = 0; i < vpGetStatCount(); ++i) {
    VPstatinfo info;
    vpGetStat(i, &info);
    if (std::string(info.group) == group && std::string(info.name) == name)
      return info.value;
  }
  ADD_FAILURE() << "no statistic " << group << "." << name;
  return 0;
}

class TemporalDrift : public ::testing::TestWithParam<bool> {};

TEST_P(TemporalDrift, TenThousandFramesStayWithinTheTolerance) {
  const bool spatial = GetParam();
  Scene s;
  const Status loaded =
      LoadMesh(std::string(VPSIM_SOURCE_DIR) +
                   "/data/meshes/stanford_bunny_bun_zipper_res3.ply.xz",
               &s.mesh);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  s.radius = BoundingRadius(s.mesh, s.center);
  VPcontext* context = MakeContext(s, spatial);
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  VPint on = 0;
  vpGetIntegerv(VP_TEMPORAL_COHERENCE, &on);
  EXPECT_EQ(on, 1);

  analysis::ReferencePipeline reference;
  reference.Viewport(0, 0, 1024, 1024);
  std::vector<analysis::WindowVertex> ref_out;
  std::vector<analysis::ChipVertex> aligned;
  uint64_t violations = 0, compared = 0, frames_reusing = 0;
  double worst = 0, reused = 0, uploaded = 0;
  std::vector<VPoutputvertex> last;
  double p[16], look[16];
  for (int frame = 0; frame < kFrames; ++frame) {
    View(s, frame, p, look);
    last = DrawFrame(s, p, look);
    ASSERT_EQ(vpGetError(), VP_NO_ERROR)
        << "frame " << frame << ": " << vpGetErrorMessage();
    const double r = StatValue("driver", "temporal_reused");
    if (spatial && r > 0) {
      ASSERT_EQ(StatValue("coherence", "spatio_temporal_vertices"), r)
          << "frame " << frame;
    }
    reused += r;
    uploaded += StatValue("driver", "temporal_uploaded");
    frames_reusing += r > 0;
    reference.MatrixMode(analysis::MatrixStack::kProjection);
    reference.LoadMatrix(p);
    reference.MatrixMode(analysis::MatrixStack::kModelview);
    reference.LoadMatrix(look);
    reference.Transform(s.mesh.positions.data(), s.mesh.vertex_count(),
                        &ref_out);
    aligned.assign(s.mesh.vertex_count(),
                   analysis::ChipVertex{0, 0, 0, 0, true});
    for (const VPoutputvertex& v : last)
      aligned[v.vertex] = {v.x, v.y, v.z, v.w, v.clipped != 0};
    const analysis::ScreenError e = analysis::CompareScreen(
        ref_out, aligned.data(), aligned.size(), 1024, 1024, 0, 1, 1.0);
    compared += e.compared;
    violations += e.over_tolerance;
    worst = std::max(worst, e.max_px);
    ASSERT_EQ(e.over_tolerance, 0u)
        << "frame " << frame << ": max " << e.max_px << " px";
  }
  vpDestroyContext(context);
  EXPECT_EQ(violations, 0u);
  EXPECT_GT(compared, uint64_t(kFrames) * 1000);
  // The kept vertices were reused: most frames only send dM.
  EXPECT_GT(frames_reusing, uint64_t(kFrames) * 9 / 10);
  EXPECT_GT(reused, 10 * uploaded);

  // The last frame, drawn by a fresh context (every vertex uploaded, a plain
  // transform), is the same bits: nothing built up over the path.
  VPcontext* fresh = MakeContext(s, spatial);
  const std::vector<VPoutputvertex> direct = DrawFrame(s, p, look);
  ASSERT_EQ(vpGetError(), VP_NO_ERROR) << vpGetErrorMessage();
  EXPECT_EQ(StatValue("driver", "temporal_reused"), 0.0);
  vpDestroyContext(fresh);
  ASSERT_EQ(direct.size(), last.size());
  for (size_t i = 0; i < last.size(); ++i) {
    ASSERT_EQ(last[i].vertex, direct[i].vertex) << i;
    ASSERT_EQ(last[i].clipped, direct[i].clipped) << i;
    ASSERT_EQ(last[i].x, direct[i].x) << i;
    ASSERT_EQ(last[i].y, direct[i].y) << i;
    ASSERT_EQ(last[i].z, direct[i].z) << i;
    ASSERT_EQ(last[i].w, direct[i].w) << i;
  }
  std::printf(
      "%s drift: %d frames, %llu vertices compared, 0 violations, worst "
      "%.3f px; "
      "reused %.0f vertices, uploaded %.0f\n",
      spatial ? "spatio-temporal" : "temporal", kFrames,
      (unsigned long long)compared, worst, reused, uploaded);
}

INSTANTIATE_TEST_SUITE_P(Forms, TemporalDrift, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& param_info) {
                           return param_info.param
                                      ? std::string("SpatioTemporal")
                                      : std::string("Temporal");
                         });

}  // namespace
}  // namespace vpsim
