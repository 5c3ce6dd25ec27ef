// Simulator speed with lighting (§6): nanoseconds per simulated vertex for a
// lit bunny frame with 1 and 8 lights (fixed point and float32), beside Mesa
// llvmpipe's own fixed-function T&L on the same vertices, normals, lights and
// material in the same run (OSMesa, GL_RASTERIZER_DISCARD so that only
// vertex processing is timed; feedback mode where the context has no
// rasterizer discard). Wall-clock time (UseRealTime), since llvmpipe may
// use threads of its own. The ratios of the medians are printed at the end.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench/bench_fixtures.h"
#include "bench/bench_view.h"
#include "vpsim/vp.h"

#if VPSIM_HAVE_OSMESA
#include <GL/osmesa.h>
#include <GL/gl.h>
#endif

namespace {

const vpsim::Mesh& BenchMesh() {
  static const vpsim::Mesh mesh =
      vpsim::bench::LoadBenchMesh(vpsim::bench::DefaultBenchMesh());
  return mesh;
}

// Light i of n: directional, spread around the view axis (as vpsim run).
void LightValues(int i, int n, float pos[4], float colour[4]) {
  const double a = 2 * M_PI * i / n;
  pos[0] = float(std::cos(a));
  pos[1] = float(std::sin(a));
  pos[2] = 1.5f;
  pos[3] = 0;
  const float grey = float(0.9 / n + 0.1);
  colour[0] = colour[1] = colour[2] = grey;
  colour[3] = 1;
}
constexpr float kSpecular[4] = {0.5f, 0.5f, 0.5f, 1};
constexpr float kShininess = 32;

void BM_SimulatedLitFrame(benchmark::State& state, VPenum mode) {
  const int lights = int(state.range(0));
  const vpsim::Mesh& mesh = BenchMesh();
  double p[16], mv[16];
  vpsim::bench::ViewMatrices(mesh, p, mv);
  VPcontext* context = vpsim::bench::CreateMeshContext(mesh, true);
  vpHint(VP_PRECISION_MODE, mode);
  for (int i = 0; i < lights; ++i) {
    float pos[4], colour[4];
    LightValues(i, lights, pos, colour);
    vpLightfv(VP_LIGHT0 + VPenum(i), VP_POSITION, pos);
    vpLightfv(VP_LIGHT0 + VPenum(i), VP_DIFFUSE, colour);
    vpLightfv(VP_LIGHT0 + VPenum(i), VP_SPECULAR, colour);
    vpEnable(VP_LIGHT0 + VPenum(i));
  }
  vpMaterialfv(VP_FRONT, VP_SPECULAR, kSpecular);
  vpMaterialf(VP_FRONT, VP_SHININESS, kShininess);
  vpEnable(VP_LIGHTING);
  vpEnable(VP_NORMALIZE);
  vpsim::bench::LoadMatrices(p, mv);
  vpsim::bench::DrawFrames(state, mesh);
  VPframestats s;
  vpGetFrameStats(&s);
  state.counters["lighting_issue_ratio"] =
      s.lighting_issues == 0 ? 0.0 : double(s.float32_lighting_issues) / double(s.lighting_issues);
  vpsim::bench::SetNsPerVertex(state, mesh.vertex_count());
  vpDestroyContext(context);
}

#if VPSIM_HAVE_OSMESA
// llvmpipe's fixed-function T&L on the same vertices: GL_RASTERIZER_DISCARD
// (GL 3.0) keeps rasterisation out, glFinish waits for the vertex work.
void BM_MesaLlvmpipeLit(benchmark::State& state) {
  const int lights = int(state.range(0));
  const vpsim::Mesh& mesh = BenchMesh();
  double p[16], mv[16];
  vpsim::bench::ViewMatrices(mesh, p, mv);
  std::vector<unsigned char> pixels(1024 * 1024 * 4);
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (ctx == nullptr || !OSMesaMakeCurrent(ctx, pixels.data(), GL_UNSIGNED_BYTE, 1024, 1024)) {
    state.SkipWithError("OSMesa context failed");
    return;
  }
  glViewport(0, 0, 1024, 1024);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(p);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  for (int i = 0; i < lights; ++i) {
    float pos[4], colour[4];
    LightValues(i, lights, pos, colour);
    glLightfv(GL_LIGHT0 + GLenum(i), GL_POSITION, pos);
    glLightfv(GL_LIGHT0 + GLenum(i), GL_DIFFUSE, colour);
    glLightfv(GL_LIGHT0 + GLenum(i), GL_SPECULAR, colour);
    glEnable(GL_LIGHT0 + GLenum(i));
  }
  glMaterialfv(GL_FRONT, GL_SPECULAR, kSpecular);
  glMaterialf(GL_FRONT, GL_SHININESS, kShininess);
  glEnable(GL_LIGHTING);
  glEnable(GL_NORMALIZE);
  glLoadMatrixd(mv);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, mesh.positions.data());
  glNormalPointer(GL_FLOAT, 0, mesh.normals.data());
  constexpr GLenum kRasterizerDiscard = 0x8C89;
  glEnable(kRasterizerDiscard);
  const bool discard = glGetError() == GL_NO_ERROR;
  std::vector<GLfloat> feedback;
  if (!discard) {
    feedback.resize(mesh.indices.size() * 8 + 64);
    glFeedbackBuffer(GLsizei(feedback.size()), GL_3D_COLOR, feedback.data());
    glRenderMode(GL_FEEDBACK);
  }
  for (auto _ : state) {
    glDrawElements(GL_TRIANGLES, GLsizei(mesh.indices.size()), GL_UNSIGNED_INT,
                   mesh.indices.data());
    glFinish();
  }
  state.SetLabel(discard ? "rasterizer discard" : "feedback");
  vpsim::bench::SetNsPerVertex(state, mesh.vertex_count());
  OSMesaDestroyContext(ctx);
}
BENCHMARK(BM_MesaLlvmpipeLit)->Arg(1)->Arg(8)->UseRealTime()->Unit(benchmark::kMicrosecond);
#endif

BENCHMARK_CAPTURE(BM_SimulatedLitFrame, uniform_fixed, VPenum(VP_UNIFORM_FIXED))
    ->Arg(1)
    ->Arg(8)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SimulatedLitFrame, float32, VPenum(VP_FLOAT32))
    ->Arg(1)
    ->Arg(8)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// Median ns/vertex of each benchmark, and each simulated one against Mesa's
// with the same number of lights.
class RatioReporter : public vpsim::bench::MedianReporter {
 public:
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nns per vertex (median wall clock, %zu vertices); simulated / Mesa llvmpipe "
                "with the same lights:\n",
                BenchMesh().vertex_count());
    for (const auto& [name, ns] : medians_) {
      const std::string lights = name.substr(name.rfind('/') + 1);
      const auto mesa = medians_.find("BM_MesaLlvmpipeLit/" + lights);
      if (mesa == medians_.end() || name == mesa->first) {
        std::printf("  %-45s %9.2f ns\n", name.c_str(), ns);
      } else {
        std::printf("  %-45s %9.2f ns  %7.2fx Mesa\n", name.c_str(), ns, ns / mesa->second);
      }
    }
  }

 private:
  void Keep(const Run& run) override {
    // Wall-clock time per iteration (microseconds) over the vertices.
    if (run.counters.count("ns_per_vertex") != 0) {
      std::string name = run.run_name.str();
      if (name.ends_with("/real_time")) name.resize(name.size() - 10);
      medians_[name] =
          run.GetAdjustedRealTime() * 1e3 / double(BenchMesh().vertex_count());
    }
  }

  std::map<std::string, double> medians_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  return vpsim::bench::RunBenchmarks(&reporter);
}
