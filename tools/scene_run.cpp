#include "tools/scene_run.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numbers>

#include "analysis/reference_pipeline.h"
#include "chip_model/chip_config.h"
#include "chip_model/fidelity.h"
#include "tools/json_writer.h"
#include "workloads/scene.h"

namespace vpsim {
namespace {

using Matrix = std::array<double, 16>;

Matrix Multiply(const Matrix& a, const Matrix& b) {
  Matrix c{};
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      double sum = 0.0;
      for (int k = 0; k < 4; ++k) sum += a[k * 4 + row] * b[col * 4 + k];
      c[col * 4 + row] = sum;
    }
  }
  return c;
}

// gluLookAt, column-major (the same basis as `vpsim run`).
Matrix LookAt(const CameraPose& pose) {
  double f[3], s[3], u[3];
  for (int i = 0; i < 3; ++i) f[i] = pose.target[i] - pose.eye[i];
  const double fl = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (double& v : f) v /= fl;
  s[0] = f[1] * pose.up[2] - f[2] * pose.up[1];
  s[1] = f[2] * pose.up[0] - f[0] * pose.up[2];
  s[2] = f[0] * pose.up[1] - f[1] * pose.up[0];
  const double sl = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  for (double& v : s) v /= sl;
  u[0] = s[1] * f[2] - s[2] * f[1];
  u[1] = s[2] * f[0] - s[0] * f[2];
  u[2] = s[0] * f[1] - s[1] * f[0];
  const double rows[3][3] = {
      {s[0], s[1], s[2]}, {u[0], u[1], u[2]}, {-f[0], -f[1], -f[2]}};
  Matrix m{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[c * 4 + r] = rows[r][c];
    m[12 + r] = -(rows[r][0] * pose.eye[0] + rows[r][1] * pose.eye[1] +
                  rows[r][2] * pose.eye[2]);
  }
  m[15] = 1;
  return m;
}

// The chip configuration file the context reads: a shipped name under
// ConfigsDir() or the scene's (already resolved) path.
std::string ConfigPath(const std::string& chip) {
  const bool is_path =
      chip.find('/') != std::string::npos || chip.ends_with(".cfg");
  return is_path ? chip : ConfigsDir() + "/" + chip + ".cfg";
}

// Destroys the context on every return path.
struct ContextGuard {
  VPcontext* context = nullptr;
  ~ContextGuard() {
    if (context != nullptr) vpDestroyContext(context);
  }
};

}  // namespace

Status RunScene(const RunOptions& options, RunResult* result) {
  for (const std::string& flag : options.flags_given) {
    if (flag != "--chip" && flag != "--mode" && flag != "--frames" &&
        flag != "--out" && flag != "--fidelity") {
      return Status::Error("vpsim run: " + flag + " with a scene (" +
                           options.scene +
                           " sets it; only --chip, --mode, --frames, --out, "
                           "--fidelity and --quiet apply)");
    }
  }
  auto given = [&](const char* flag) {
    return std::find(options.flags_given.begin(), options.flags_given.end(),
                     flag) != options.flags_given.end();
  };
  Scene scene;
  if (Status s = ReadScene(options.scene, &scene); !s.ok()) return s;
  if (given("--chip")) scene.chip = options.chip;
  if (given("--mode")) scene.mode = options.mode;
  const int frames = given("--frames") ? options.frames : scene.camera.frames;

  ChipConfig config;
  if (Status s = ResolveChipConfig(scene.chip, ConfigsDir(), &config);
      !s.ok()) {
    return Status::Error(scene.path + ": chip: " + s.message());
  }
  Fidelity fidelity = Fidelity::kApproximate;
  if (Status s = ParseFidelity(options.fidelity, &fidelity); !s.ok()) {
    return Status::Error("vpsim run: --" + s.message());
  }
  SceneGeometry geometry;
  if (Status s = BuildSceneGeometry(scene, &geometry); !s.ok()) return s;
  for (const std::string& note : geometry.skipped) {
    std::fprintf(stderr, "vpsim run: %s: %s\n", scene.path.c_str(),
                 note.c_str());
  }

  // As in Run: the API's chip takes the process default fidelity.
  const Fidelity previous_fidelity = DefaultFidelity();
  SetDefaultFidelity(fidelity);
  char error[1024] = "";
  ContextGuard guard;
  guard.context = vpCreateContextFromConfig(ConfigPath(scene.chip).c_str(),
                                            error, sizeof error);
  SetDefaultFidelity(previous_fidelity);
  if (guard.context == nullptr) return Status::Error(error);
  vpMakeCurrent(guard.context);

  result->mesh = scene.path;
  result->vertices = geometry.drawn_vertices;
  result->triangles = geometry.drawn_triangles;
  result->frames.clear();

  // Static geometry: every mesh uploaded once, drawn once per instance.
  std::vector<VPuint> buffers(2 * geometry.meshes.size());
  vpGenBuffers(VPsizei(buffers.size()), buffers.data());
  for (size_t m = 0; m < geometry.meshes.size(); ++m) {
    const Mesh& mesh = geometry.meshes[m];
    vpBindBuffer(VP_ARRAY_BUFFER, buffers[2 * m]);
    vpBufferData(VP_ARRAY_BUFFER,
                 VPsizeiptr(mesh.positions.size() * sizeof(float)),
                 mesh.positions.data(), VP_STATIC_DRAW);
    vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, buffers[2 * m + 1]);
    vpBufferData(VP_ELEMENT_ARRAY_BUFFER,
                 VPsizeiptr(mesh.indices.size() * sizeof(uint32_t)),
                 mesh.indices.data(), VP_STATIC_DRAW);
  }
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpViewport(0, 0, scene.width, scene.height);
  vpHint(VP_PRECISION_MODE, scene.mode == "float32" ? VP_FLOAT32
                            : scene.mode == "view-dependent"
                                ? VP_VIEW_DEPENDENT
                                : VP_UNIFORM_FIXED);
  vpPrecisionf(VP_SCREEN_TOLERANCE, float(scene.tolerance_px));
  vpPrecisioni(VP_VERTEX_BITS, scene.bits);
  // TODO(lighting): apply scene.lights (vpLight* for VP_LIGHT0 + i, with the
  // view matrix loaded, so positions are in world coordinates) and each
  // draw's scene.materials[draw.material] (vpMaterial*), and send normals
  // (Mesh::normals), once the lighting API is in vp.h. Until then the scene
  // reader validates them and the run is transform-only.
  if (vpGetError() != VP_NO_ERROR) {
    return Status::Error(
        "vpsim run: " + scene.path +
        ": setting up the context failed: " + vpGetErrorMessage());
  }

  analysis::ReferencePipeline reference;
  reference.Viewport(0, 0, scene.width, scene.height);
  double near_plane = 0, far_plane = 0;
  SceneClipPlanes(scene, geometry, &near_plane, &far_plane);
  const double aspect = double(scene.width) / scene.height;
  const double top = near_plane * std::tan(scene.camera.fov_degrees *
                                           std::numbers::pi / 360.0);
  const double right = top * aspect;

  const bool write = !options.out_dir.empty();
  if (write && mkdir(options.out_dir.c_str(), 0755) != 0 && errno != EEXIST) {
    return Status::Error("vpsim run: cannot create output folder " +
                         options.out_dir + ": " + std::strerror(errno));
  }
  std::ofstream csv;
  if (write) {
    csv.open(options.out_dir + "/frames.csv");
    csv << "frame,draws,vertices,clipped,bus_bytes,float32_bus_bytes,"
           "bus_bytes_ratio,lane_occupancy,bit_utilisation,bits_per_coordinate,"
           "frame_cycles,float32_frame_cycles,speedup,max_error_px,rms_error_"
           "px,"
           "violations,object_rms,object_max,max_depth_error\n";
  }
  if (!options.quiet) {
    std::printf(
        "vpsim run: scene %s%s%s: %zu meshes, %zu draws, %llu vertices, "
        "%llu triangles per frame, chip %s, %dx%d, %s, tolerance %g px, "
        "fidelity %s\n",
        scene.path.c_str(), scene.name.empty() ? "" : " ", scene.name.c_str(),
        geometry.meshes.size(), geometry.draws.size(),
        (unsigned long long)geometry.drawn_vertices,
        (unsigned long long)geometry.drawn_triangles, config.name.c_str(),
        scene.width, scene.height, scene.mode.c_str(), scene.tolerance_px,
        ToString(fidelity));
    std::printf("%5s %10s %10s %6s %6s %6s %10s %10s %7s %9s %6s\n", "frame",
                "bytes_f32", "bytes_fix", "ratio", "lanes", "bits",
                "cycles_f32", "cycles_fix", "speedup", "max_px", "viol");
  }

  std::vector<analysis::WindowVertex> ref_out;
  std::vector<VPoutputvertex> chip_out;
  std::vector<analysis::ChipVertex> aligned;
  analysis::ErrorAccumulator errors;
  for (int frame = 0; frame < frames; ++frame) {
    const Matrix view = LookAt(ScenePose(scene, geometry, frame));
    vpMatrixMode(VP_PROJECTION);
    vpLoadIdentity();
    vpFrustum(-right, right, -top, top, near_plane, far_plane);
    vpMatrixMode(VP_MODELVIEW);
    reference.MatrixMode(analysis::MatrixStack::kProjection);
    reference.LoadIdentity();
    reference.Frustum(-right, right, -top, top, near_plane, far_plane);
    reference.MatrixMode(analysis::MatrixStack::kModelview);

    const auto start = std::chrono::steady_clock::now();
    uint32_t bound = UINT32_MAX;
    for (const SceneDraw& draw : geometry.draws) {
      const Matrix modelview = Multiply(view, draw.model);
      vpLoadMatrixd(modelview.data());
      if (draw.mesh != bound) {
        bound = draw.mesh;
        vpBindBuffer(VP_ARRAY_BUFFER, buffers[2 * bound]);
        vpVertexPointer(3, VP_FLOAT, 0, nullptr);
        vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, buffers[2 * bound + 1]);
      }
      vpDrawElements(VP_TRIANGLES,
                     VPsizei(geometry.meshes[draw.mesh].indices.size()),
                     VP_UNSIGNED_INT, nullptr);
    }
    vpSwapBuffers();
    const double simulator_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    if (vpGetError() != VP_NO_ERROR) {
      return Status::Error("vpsim run: " + scene.path + ": frame " +
                           std::to_string(frame) + ": " + vpGetErrorMessage());
    }

    FrameResult fr;
    fr.frame = frame;
    fr.simulator_seconds = simulator_seconds;
    vpGetFrameStats(&fr.stats);
    const VPuint stat_count = vpGetStatCount();
    for (VPuint i = 0; i < stat_count; ++i) {
      VPstatinfo info;
      vpGetStat(i, &info);
      fr.all_stats.emplace_back(std::string(info.group) + "." + info.name,
                                info.value);
      if (std::string(info.group) == "cycle_model" &&
          std::string(info.name) == "approximate_frame_cycles") {
        fr.approximate_frame_cycles = uint64_t(info.value);
      }
    }
    // The chip's output is in draw order; each draw is checked against the
    // reference with its own modelview.
    const VPuint n = vpGetOutputVertexCount();
    chip_out.resize(n);
    if (n > 0) vpReadOutputVertices(0, n, chip_out.data());
    errors.Reset();
    size_t next = 0;
    for (size_t d = 0; d < geometry.draws.size(); ++d) {
      const SceneDraw& draw = geometry.draws[d];
      const Mesh& mesh = geometry.meshes[draw.mesh];
      const Matrix modelview = Multiply(view, draw.model);
      reference.LoadMatrix(modelview.data());
      reference.Transform(mesh.positions.data(), mesh.vertex_count(), &ref_out);
      // Vertices the draw did not send stay flagged clipped.
      aligned.assign(mesh.vertex_count(),
                     analysis::ChipVertex{0, 0, 0, 0, true});
      for (; next < chip_out.size() && chip_out[next].draw == d; ++next) {
        const VPoutputvertex& v = chip_out[next];
        if (v.vertex < aligned.size()) {
          aligned[v.vertex] = {v.x, v.y, v.z, v.w, v.clipped != 0};
        }
      }
      errors.Add(ref_out, aligned.data(), aligned.size(), scene.width,
                 scene.height, 0.0, 1.0, scene.tolerance_px);
    }
    fr.error = errors.Result();
    const VPframestats& s = fr.stats;
    if (!options.quiet) {
      std::printf(
          "%5d %10llu %10llu %6.3f %6.3f %6.2f %10llu %10llu %7.3f %9.4f "
          "%6llu\n",
          frame, (unsigned long long)s.float32_bus_bytes,
          (unsigned long long)s.bus_bytes, s.bus_bytes_ratio, s.lane_occupancy,
          s.bits_per_coordinate, (unsigned long long)s.float32_frame_cycles,
          (unsigned long long)s.frame_cycles, s.speedup, fr.error.max_px,
          (unsigned long long)fr.error.over_tolerance);
    }
    if (write) {
      csv << frame << ',' << s.draws << ',' << s.vertices << ','
          << s.clipped_vertices << ',' << s.bus_bytes << ','
          << s.float32_bus_bytes << ',' << s.bus_bytes_ratio << ','
          << s.lane_occupancy << ',' << s.bit_utilisation << ','
          << s.bits_per_coordinate << ',' << s.frame_cycles << ','
          << s.float32_frame_cycles << ',' << s.speedup << ','
          << fr.error.max_px << ',' << fr.error.rms_px << ','
          << fr.error.over_tolerance << ',' << fr.error.object_rms << ','
          << fr.error.object_max << ',' << fr.error.max_depth_error << '\n';
    }
    result->frames.push_back(std::move(fr));
  }

  if (write) {
    std::ofstream out(options.out_dir + "/frames.json");
    JsonWriter json(out);
    json.BeginObject();
    json.Field("scene", scene.path);
    json.Field("name", scene.name);
    json.Field("meshes", uint64_t(geometry.meshes.size()));
    json.Field("draws_per_frame", uint64_t(geometry.draws.size()));
    json.Field("vertices", geometry.drawn_vertices);
    json.Field("triangles", geometry.drawn_triangles);
    json.Field("chip", config.name);
    json.Field("width", uint64_t(scene.width));
    json.Field("height", uint64_t(scene.height));
    json.Field("tolerance_px", scene.tolerance_px);
    json.Field("mode", scene.mode);
    json.Field("fidelity", options.fidelity);
    json.Key("frames");
    json.BeginArray();
    for (const FrameResult& fr : result->frames) {
      json.BeginObject();
      json.Field("frame", uint64_t(fr.frame));
      const VPframestats& s = fr.stats;
      json.Field("bus_bytes", s.bus_bytes);
      json.Field("float32_bus_bytes", s.float32_bus_bytes);
      json.Field("bus_bytes_ratio", s.bus_bytes_ratio);
      json.Field("lane_occupancy", s.lane_occupancy);
      json.Field("bit_utilisation", s.bit_utilisation);
      json.Field("bits_per_coordinate", s.bits_per_coordinate);
      json.Field("frame_cycles", s.frame_cycles);
      json.Field("float32_frame_cycles", s.float32_frame_cycles);
      json.Field("speedup", s.speedup);
      json.Field("max_error_px", fr.error.max_px);
      json.Field("rms_error_px", fr.error.rms_px);
      json.Field("violations", fr.error.over_tolerance);
      json.Field("object_rms", fr.error.object_rms);
      json.Field("object_max", fr.error.object_max);
      json.Field("simulator_seconds", fr.simulator_seconds);
      if (fidelity == Fidelity::kCycle) {
        json.Field("approximate_frame_cycles", fr.approximate_frame_cycles);
      }
      json.Key("stats");
      json.BeginObject();
      for (const auto& [name, value] : fr.all_stats) json.Field(name, value);
      json.EndObject();
      json.EndObject();
    }
    json.EndArray();
    json.EndObject();
  }
  if (!options.quiet) {
    double seconds = 0, cycles = 0;
    for (const FrameResult& f : result->frames) {
      seconds += f.simulator_seconds;
      cycles += double(f.stats.frame_cycles);
    }
    const double count = double(std::max<size_t>(result->frames.size(), 1));
    std::printf("%zu frames, %llu violations, max error %.4f px\n",
                result->frames.size(),
                (unsigned long long)result->total_violations(),
                result->max_error_px());
    std::printf(
        "fidelity %s: mean frame cycles %.0f, simulator %.3f ms per frame "
        "(draws to swap, arithmetic included)\n",
        ToString(fidelity), cycles / count, 1e3 * seconds / count);
  }
  return Status::Ok();
}

}  // namespace vpsim
