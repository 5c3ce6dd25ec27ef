// Shared by the viz suites: a small run of the bundled bunny that keeps one
// frame's per-vertex data.
#ifndef VPSIM_TESTS_VIZ_VIZ_TEST_UTIL_H_
#define VPSIM_TESTS_VIZ_VIZ_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <string>

#include "tools/run_command.h"
#include "workloads/mesh_loader.h"

namespace vpsim::testing_viz {

// 256x256, 3 frames, view-dependent; frame 1 kept (RunResult::vertex_data).
inline RunOptions SmallRun() {
  RunOptions o;
  o.frames = 3;
  o.width = 256;
  o.height = 256;
  o.mode = "view-dependent";
  o.vtp_frame = 1;
  o.out_dir = "";
  o.quiet = true;
  return o;
}

inline Mesh BundledBunny() {
  Mesh mesh;
  const Status s = LoadMesh(
      DataDir() + "/meshes/stanford_bunny_bun_zipper_res3.ply.xz", &mesh);
  EXPECT_TRUE(s.ok()) << s.message();
  return mesh;
}

inline std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/vpsim_viz_" + name;
}

}  // namespace vpsim::testing_viz

#endif  // VPSIM_TESTS_VIZ_VIZ_TEST_UTIL_H_
