// The view-dependent planner's cost against mesh size, with and without node
// culling, as a share of simulating the whole frame, and a culled frame's
// ns per vertex beside the plain float transform loop, all in one run.
//
// Meshes: the bundled bunny, the full bunny, the dragon (res3) and the
// largest shared mesh (the DHFR blobby surface). Views: "fill" (the shared
// view of bench_view.h: the mesh fills the 1024x1024 window) and "close"
// (the eye at 1.73 bounding radii, a 20 degree field, as vpsim run --fov 20
// --distance-scale 0.3: most of the mesh is beside the view, so frustum
// culling has work to skip).
// At the end the reporter prints, per mesh and view, the medians of:
//   planner / frame            the §4.4 walk alone over a whole frame
//   planner+culling / frame    the walk plus node culling (frustum and back
//                              faces) over a whole frame with culling on
//   frame / float loop         simulated frame ns per mesh vertex over the
//                              plain float loop's
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "api/context.h"
#include "bench/bench_fixtures.h"
#include "bench/bench_view.h"
#include "driver/bounding_cube.h"
#include "driver/node_culling.h"
#include "driver/octree.h"
#include "driver/stream_encoder.h"
#include "driver/view_planner.h"
#include "vpsim/vp.h"
#include "workloads/mesh_loader.h"

namespace {

struct BenchMeshInfo {
  const char* name;
  std::string path;
};

std::vector<BenchMeshInfo> Meshes() {
  const std::string shared = VPSIM_SHARED_MESHES;
  return {
      {"bundled_bunny",
       std::string(VPSIM_SOURCE_DIR) +
           "/data/meshes/stanford_bunny_bun_zipper_res3.ply.xz"},
      {"full_bunny", shared + "/stanford_bunny_bun_zipper.ply.xz"},
      {"dragon", shared + "/stanford_dragon_vrip_res3.ply.xz"},
      {"blobby_70k", shared + "/dhfr_5dfr_blobby_surface.obj.xz"},
  };
}

const vpsim::Mesh* LoadCached(const std::string& path) {
  static std::map<std::string, std::unique_ptr<vpsim::Mesh>> cache;
  auto& slot = cache[path];
  if (!slot) {
    auto mesh = std::make_unique<vpsim::Mesh>();
    if (!std::filesystem::exists(path) ||
        !vpsim::LoadMesh(path, mesh.get()).ok()) {
      return nullptr;
    }
    slot = std::move(mesh);
  }
  return slot.get();
}

// bench_view.h's view, or the close one: the eye at 1.73 r instead of 2 r,
// a 20 degree field instead of 60 (near plane 0.365 r, far/near 100).
void View(const vpsim::Mesh& mesh, bool close, double projection[16],
          double modelview[16]) {
  vpsim::bench::ViewMatrices(mesh, projection, modelview);
  if (!close) return;
  double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], double(mesh.positions[3 * i + a]));
      hi[a] = std::max(hi[a], double(mesh.positions[3 * i + a]));
    }
  }
  double r = 0;
  for (int a = 0; a < 3; ++a) r += 0.25 * (hi[a] - lo[a]) * (hi[a] - lo[a]);
  r = std::sqrt(r);
  const double d = 1.73 * r, n = 0.5 * (d - r), f = 100 * n,
               t = n * std::tan(M_PI / 18);
  projection[0] = projection[5] = n / t;
  projection[10] = -(f + n) / (f - n);
  projection[14] = -2 * f * n / (f - n);
  modelview[14] = -0.5 * (lo[2] + hi[2]) - d;
}

void Multiply(const double* a, const double* b, double* c) {
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += a[k * 4 + row] * b[col * 4 + k];
      c[col * 4 + row] = sum;
    }
  }
}

void BM_FloatLoop(benchmark::State& state, std::string path) {
  const vpsim::Mesh* mesh = LoadCached(path);
  if (mesh == nullptr) return state.SkipWithError(("no mesh " + path).c_str());
  double p[16], mv[16];
  vpsim::bench::ViewMatrices(*mesh, p, mv);
  vpsim::bench::FloatTransformLoop(state, *mesh, p, mv);
}

// A whole view-dependent frame through the API (static buffers, resident
// indices), node culling off or on (frustum and back faces, VP_CULL_FACE on).
void BM_Frame(benchmark::State& state, std::string path, bool close,
              bool cull) {
  const vpsim::Mesh* mesh = LoadCached(path);
  if (mesh == nullptr) return state.SkipWithError(("no mesh " + path).c_str());
  double p[16], mv[16];
  View(*mesh, close, p, mv);
  VPcontext* context = vpsim::bench::CreateMeshContext(*mesh);
  vpHint(VP_PRECISION_MODE, VP_VIEW_DEPENDENT);
  vpPrecisioni(VP_NODE_CULLING,
               cull ? VP_NODE_CULL_FRUSTUM | VP_NODE_CULL_BACK_FACE : 0);
  if (cull) vpEnable(VP_CULL_FACE);
  vpsim::bench::LoadMatrices(p, mv);
  // One frame outside the timing: the octree and culling mesh are built
  // once per buffer (§4.1), not per frame.
  vpDrawElements(VP_TRIANGLES, VPsizei(mesh->indices.size()), VP_UNSIGNED_INT,
                 nullptr);
  vpSwapBuffers();
  vpsim::bench::DrawFrames(state, *mesh);
  VPframestats s;
  vpGetFrameStats(&s);
  state.counters["sent"] = double(s.vertices);
  state.counters["bus_bytes"] = double(s.bus_bytes);
  vpsim::bench::SetNsPerVertex(state, mesh->vertex_count());
  vpDestroyContext(context);
}

// The planner alone, or the planner and node culling, as the driver runs
// them for that frame.
void BM_Planner(benchmark::State& state, std::string path, bool close,
                bool cull) {
  const vpsim::Mesh* mesh = LoadCached(path);
  if (mesh == nullptr) return state.SkipWithError(("no mesh " + path).c_str());
  double p[16], mv[16];
  View(*mesh, close, p, mv);
  vpsim::BoundingCube cube;
  if (!vpsim::ComputeBoundingCube(mesh->positions.data(), 3,
                                  mesh->vertex_count(), &cube)
           .ok()) {
    return state.SkipWithError("bad mesh");
  }
  const vpsim::Octree tree =
      vpsim::BuildOctree(mesh->positions.data(), 3, mesh->vertex_count(), cube);
  double object_from_normalized[16], clip_from_object[16], m[16];
  cube.ObjectFromNormalized(object_from_normalized);
  Multiply(p, mv, clip_from_object);
  Multiply(clip_from_object, object_from_normalized, m);
  const vpsim::Viewport viewport{0, 0, 1024, 1024, 0, 1};
  vpsim::ViewPlan plan;
  vpsim::NodeCuller culler;
  vpsim::NodeCullingPolicy policy;
  policy.frustum = policy.back_face = true;
  vpsim::CullingSource source;
  source.positions = mesh->positions.data();
  source.cube = &cube;
  source.indices = mesh->indices.data();
  source.index_count = mesh->indices.size();
  source.indexed = true;
  source.buffer_id = 1;  // kept, as for a resident buffer
  vpsim::CulledDraw culled;
  vpsim::PlanViewDependent(tree, p, m, viewport, 1.0, &plan);
  // Resident indices: sent whole, the draw costs its vertex blocks.
  auto whole = [&plan] {
    uint64_t bytes = 0;
    for (const vpsim::PlannedRange& r : plan.ranges)
      bytes += vpsim::VertexBlockBytes(r.bits, r.count);
    return bytes;
  };
  vpsim::NodeCuller::Outcome outcome =
      vpsim::NodeCuller::Outcome::kNothingDropped;
  if (cull)
    culler.Cull(tree, source, m, plan.ranges, policy, whole(),
                &culled);  // builds the mesh
  for (auto _ : state) {
    vpsim::PlanViewDependent(tree, p, m, viewport, 1.0, &plan);
    if (cull)
      outcome =
          culler.Cull(tree, source, m, plan.ranges, policy, whole(), &culled);
    benchmark::DoNotOptimize(plan.ranges.data());
    benchmark::DoNotOptimize(culled.indices.data());
  }
  state.counters["nodes_visited"] = plan.nodes_visited;
  if (cull) {
    state.counters["culled"] =
        outcome == vpsim::NodeCuller::Outcome::kCulled ? 1 : 0;
    state.counters["kept_triangles"] =
        double(culler.last_result().triangles_kept);
  }
  vpsim::bench::SetNsPerVertex(state, mesh->vertex_count());
}

// Medians of ns_per_vertex by benchmark name, and the shares at the end.
class ShareReporter : public vpsim::bench::MedianReporter {
 public:
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf(
        "\nmedian ns per mesh vertex; shares of a whole simulated frame:\n");
    std::printf("  %-14s %-5s %9s %9s %9s %9s %9s %8s %8s %8s %8s\n", "mesh",
                "view", "float", "frame", "frame_cul", "planner", "plan+cul",
                "plan/fr", "p+c/frc", "fr/flt", "frc/flt");
    for (const BenchMeshInfo& mesh : Meshes()) {
      for (const char* view : {"fill", "close"}) {
        const std::string k = std::string(mesh.name) + "_" + view;
        const double flt = Get("BM_FloatLoop/" + std::string(mesh.name));
        const double frame = Get("BM_Frame/" + k + "_nocull");
        const double frame_c = Get("BM_Frame/" + k + "_cull");
        const double plan = Get("BM_Planner/" + k + "_nocull");
        const double plan_c = Get("BM_Planner/" + k + "_cull");
        if (flt <= 0 || frame <= 0) continue;
        std::printf(
            "  %-14s %-5s %9.2f %9.2f %9.2f %9.2f %9.2f %7.1f%% %7.1f%% %7.1fx "
            "%7.1fx\n",
            mesh.name, view, flt, frame, frame_c, plan, plan_c,
            100 * plan / frame, 100 * plan_c / frame_c, frame / flt,
            frame_c / flt);
      }
    }
  }

 private:
  void Keep(const Run& run) override {
    if (run.error_occurred) return;
    auto it = run.counters.find("ns_per_vertex");
    if (it != run.counters.end())
      medians_[run.run_name.str()] = it->second.value * 1e9;
  }
  double Get(const std::string& name) const {
    auto it = medians_.find(name);
    return it == medians_.end() ? 0 : it->second;
  }
  std::map<std::string, double> medians_;
};

void RegisterAll() {
  for (const BenchMeshInfo& mesh : Meshes()) {
    benchmark::RegisterBenchmark(
        ("BM_FloatLoop/" + std::string(mesh.name)).c_str(), BM_FloatLoop,
        mesh.path)
        ->Unit(benchmark::kMicrosecond);
    for (bool close : {false, true}) {
      for (bool cull : {false, true}) {
        const std::string k = std::string(mesh.name) +
                              (close ? "_close" : "_fill") +
                              (cull ? "_cull" : "_nocull");
        benchmark::RegisterBenchmark(("BM_Frame/" + k).c_str(), BM_Frame,
                                     mesh.path, close, cull)
            ->Unit(benchmark::kMicrosecond);
        benchmark::RegisterBenchmark(("BM_Planner/" + k).c_str(), BM_Planner,
                                     mesh.path, close, cull)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RegisterAll();
  ShareReporter reporter;
  return vpsim::bench::RunBenchmarks(&reporter);
}
