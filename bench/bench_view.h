// The view the benchmarks share: a mesh filling a 1024x1024 window, 60 degree
// field of view, far/near 100 (as vpsim run's first frame).
#ifndef VPSIM_BENCH_BENCH_VIEW_H_
#define VPSIM_BENCH_BENCH_VIEW_H_

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "workloads/mesh.h"

namespace vpsim::bench {

// The full Stanford bunny from ../shared when present, else the bundled one.
inline std::string DefaultBenchMesh() {
  const std::string full =
      std::string(VPSIM_SHARED_MESHES) + "/stanford_bunny_bun_zipper.ply.xz";
  if (std::filesystem::exists(full)) return full;
  return std::string(VPSIM_SOURCE_DIR) +
         "/data/meshes/stanford_bunny_bun_zipper_res3.ply.xz";
}

// Column-major projection and modelview of that view.
inline void ViewMatrices(const Mesh& mesh, double projection[16], double modelview[16]) {
  double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], double(mesh.positions[3 * i + a]));
      hi[a] = std::max(hi[a], double(mesh.positions[3 * i + a]));
    }
  }
  double c[3], r = 0;
  for (int a = 0; a < 3; ++a) {
    c[a] = 0.5 * (lo[a] + hi[a]);
    r += 0.25 * (hi[a] - lo[a]) * (hi[a] - lo[a]);
  }
  r = std::sqrt(r);
  const double d = 2 * r, n = 0.5 * (d - r), f = 100 * n, t = n * std::tan(M_PI / 6);
  for (int i = 0; i < 16; ++i) projection[i] = modelview[i] = 0;
  projection[0] = n / t;
  projection[5] = n / t;
  projection[10] = -(f + n) / (f - n);
  projection[11] = -1;
  projection[14] = -2 * f * n / (f - n);
  modelview[0] = modelview[5] = modelview[10] = modelview[15] = 1;
  modelview[12] = -c[0];
  modelview[13] = -c[1];
  modelview[14] = -c[2] - d;
}

}  // namespace vpsim::bench

#endif  // VPSIM_BENCH_BENCH_VIEW_H_
