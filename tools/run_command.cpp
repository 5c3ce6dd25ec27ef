#include "tools/run_command.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <numbers>
#include <span>
#include <sstream>

#include "analysis/lighting_reference.h"
#include "analysis/reference_pipeline.h"
#include "analysis/representation_limit.h"
#include "api/context.h"
#include "chip_model/chip_config.h"
#include "chip_model/fidelity.h"
#include "core/cpu_clock.h"
#include "chip_model/timing_model.h"
#include "driver/bounding_cube.h"
#include "tools/fitted_context.h"
#include "tools/image_error_output.h"
#include "tools/json_writer.h"
#include "tools/run_charts.h"
#include "tools/scene_run.h"
#include "tools/vertex_frame.h"
#include "workloads/camera_path.h"
#include "viz/bits_picture.h"
#include "viz/display.h"
#include "viz/frame_export.h"
#include "workloads/mesh_loader.h"

#ifndef VPSIM_SOURCE_DIR
#define VPSIM_SOURCE_DIR "."
#endif

namespace vpsim {
namespace {

constexpr const char* kDefaultMesh = "meshes/stanford_bunny_bun_zipper_res3.ply.xz";

Status ParseInt(const std::string& flag, const std::string& value, int lo, int hi,
                int* out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || errno != 0 || v < lo || v > hi) {
    return Status::Error("vpsim run: " + flag + " " + value + ": expected an integer in [" +
                         std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  *out = int(v);
  return Status::Ok();
}

Status ParseDouble(const std::string& flag, const std::string& value, double lo,
                   double hi, double* out) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || errno != 0 || !(v >= lo && v <= hi)) {
    return Status::Error("vpsim run: " + flag + " " + value + ": expected a number in [" +
                         std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  *out = v;
  return Status::Ok();
}

bool MakeDir(const std::string& path) {
  if (mkdir(path.c_str(), 0755) == 0 || errno == EEXIST) return true;
  return false;
}

void WriteStatsJson(JsonWriter& json, const VPframestats& s) {
  json.Field("bus_bytes", s.bus_bytes);
  json.Field("float32_bus_bytes", s.float32_bus_bytes);
  json.Field("bus_bytes_ratio", s.bus_bytes_ratio);
  json.Field("lane_occupancy", s.lane_occupancy);
  json.Field("bit_utilisation", s.bit_utilisation);
  json.Field("bits_per_coordinate", s.bits_per_coordinate);
  json.Field("frame_cycles", s.frame_cycles);
  json.Field("float32_frame_cycles", s.float32_frame_cycles);
  json.Field("speedup", s.speedup);
}

// The vertex frame (RunOptions::vtp_frame / picture_frame): its per-vertex
// data into *result (when `keep`), and when writing, the .vtp and, for the
// picture frame, the PNG (tools/vertex_frame.h).
Status WriteVertexFrame(const RunOptions& options, const Mesh& mesh,
                        const std::vector<analysis::WindowVertex>& reference,
                        const std::vector<VPoutputvertex>& chip_out, int frame, bool keep,
                        bool write, RunResult* result) {
  const std::vector<DrawVertexPlan>* plans = LastFrameVertexPlans();
  const DrawVertexPlan* plan = plans != nullptr && plans->size() == 1 ? &plans->front() : nullptr;
  viz::FrameVertexData data;
  if (Status s = viz::BuildFrameVertexData(mesh.vertex_count(), chip_out.data(), chip_out.size(),
                                           reference.data(), plan, &data);
      !s.ok()) {
    return Status::Error("vpsim run: frame " + std::to_string(frame) + ": " + s.message());
  }
  viz::FrameCamera camera;
  vpGetDoublev(VP_MODELVIEW_MATRIX, camera.modelview);
  vpGetDoublev(VP_PROJECTION_MATRIX, camera.projection);
  camera.width = options.width;
  camera.height = options.height;
  const viz::MeshView view{mesh.positions.data(), mesh.vertex_count(), mesh.indices.data(),
                           mesh.indices.size()};
  if (write) {
    char title[256];
    std::snprintf(title, sizeof title, "frame %d, %s, %dx%d, tolerance %g px", frame,
                  options.mode.c_str(), options.width, options.height, options.tolerance_px);
    if (Status s = WriteVertexFrameFiles(view, data, camera, options.out_dir, frame,
                                         frame == options.picture_frame, title, options.quiet,
                                         result);
        !s.ok()) {
      return s;
    }
  }
  if (keep) {
    result->vertex_frame = frame;
    result->vertex_data = std::move(data);
    result->vertex_camera = camera;
  }
  return Status::Ok();
}

}  // namespace

uint64_t RunResult::total_violations() const {
  uint64_t n = 0;
  for (const FrameResult& f : frames) n += f.error.over_tolerance;
  return n;
}

double RunResult::max_error_px() const {
  double m = 0;
  for (const FrameResult& f : frames) m = std::max(m, f.error.max_px);
  return m;
}

std::string DataDir() {
  if (const char* dir = std::getenv("VPSIM_DATA_DIR")) return dir;
  return std::string(VPSIM_SOURCE_DIR) + "/data";
}

std::string ConfigsDir() {
  if (const char* dir = std::getenv("VPSIM_CONFIGS_DIR")) return dir;
  return std::string(VPSIM_SOURCE_DIR) + "/configs";
}

std::string RunUsage() {
  return R"(usage: vpsim run [SCENE] [options]

Orbits a camera around a mesh for some frames, draws it through the driver API
on the simulated chip and through the double-precision reference, and prints per
frame: bus bytes (float32 baseline vs fixed point), SIMD lane occupancy, frame
cycles (float32 vs fixed) and the speed-up, bits per coordinate, the largest
screen error in pixels and the number of vertices over the tolerance.

SCENE is a scene file (.yaml or .json; scenes/README.md): its meshes,
objects, camera path, viewport, precision and chip replace the mesh and orbit
options below; --chip, --mode and --frames (the first N frames of its path)
still apply, and so do the output options.

options:
  --mesh PATH          PLY, OBJ, OFF or STL, optionally .xz (default: the
                       bundled Stanford bunny, data/meshes/bun_zipper_res3)
  --frames N           frames of one full orbit (default 36)
  --width W, --height H  window size in pixels (default 1024 x 1024)
  --tolerance PX       requested screen accuracy in pixels (default 1)
  --chip NAME|FILE     chip configuration: a shipped name (geforce2,
                       pci-bus-starved, wide-simd, bit-sliced) or a .cfg file
                       (default geforce2)
  --mode MODE          uniform (fixed point, one width per draw, the default),
                       view-dependent (widths per octree node, §4) or float32
                       (the IEEE single-precision baseline)
  --bits N             send N bits per coordinate (2..32) instead of planning
  --fov DEG            vertical field of view (default 60)
  --far-over-near R    far / near plane distance ratio (default 100)
  --distance-scale K   camera distance in units of "the mesh fills the view"
                       (default 1; 4 makes it a quarter of the size)
  --out DIR            output folder for frames.csv and frames.json
                       (default vpsim-out; "" writes nothing)
  --dump-frame K       also write frame K's output vertices as CSV (index, chip
                       window x y z, reference window x y z, error in pixels)
                       and its matrices and viewport as JSON
  --fidelity F         timing model: approximate (per-batch analytic, the
                       default), cycle (cycle-stepped reference with FIFOs,
                       stalls and bus bursts; also prints the approximate
                       model's cycles and the difference) or fitted (the
                       throughput model of --model predicts each frame's
                       cycles from the driver's statistics and the stream;
                       the chip is not simulated: no output vertices, no
                       screen error, no float32 baseline)
  --model FILE         fit.json of vpsim fit, for --fidelity fitted
  --timing-only        only cycles and bytes: the chip clip-tests exactly but
                       skips divide, viewport and output storage, and the run
                       skips the reference comparison (max_px and viol are 0);
                       every statistic is the same as without it
  --spatial            with --mode view-dependent: spatial coherence (§5.1),
                       each octree node's vertices sent as deltas from its
                       centre (same output vertices, fewer bus bits)
  --cull C             skip octree nodes GL would not draw (view-dependent
                       mode): none (the default), frustum, backface (also
                       enables VP_CULL_FACE: back faces, CCW front) or all;
                       the skipped counts are driver.cull_* in frames.json;
                       a draw whose per-frame indices would cost more bus
                       bytes than culling saves is sent whole (counted in
                       driver.cull_declined_draws)
  --cull-even-if-costlier  cull such draws anyway (what culling saves in
                       transform work, at the cost of bus bytes)
  --lights N           light the mesh with N lights (0..8, default 0: off),
                       fixed to the camera, spread around the view axis
  --light-type T       directional (default), point (attenuated) or spot
  --shininess S        material shininess 0..128 (default 32)
  --specular K         material specular grey level 0..1 (default 0.5)
  --colour-bits N      output colour bits per channel 1..16 (default 8)
  --temporal           with --mode view-dependent: temporal coherence (§5.2),
                       the chip keeps each octree leaf's vertices and applies
                       the change of the matrix to them (same output vertices);
                       with --spatial too, the spatio-temporal form: leaves
                       kept as centre + deltas, dM applied to both (§5.2)
                       the change of the matrix to them (same output vertices)
  --image-error        per frame, the paper's image-space e_rms (§8, Table 1):
                       the chip's output and the double reference drawn
                       with the same rasteriser (OSMesa, at the window size)
                       and compared over R, G, B in [0, 1]; "img_rms" per
                       frame, image_rms in frames.csv, image_error in
                       frames.json. Without OSMesa it says unavailable and
                       why. Not with --timing-only or --fidelity fitted
  --image-error-pictures K
                       with --image-error: write frame K's two pictures
                       and their difference (x8) as BMP files into --out
  --vtp-frame K        write frame K's mesh with per-vertex arrays (bits,
                       planned_bits, error_px, culled, cull_reason,
                       octree_level; viz/README.md) as DIR/frame_K.vtp for
                       ParaView; with a scene, every draw's mesh in world
                       coordinates, one after another
  --picture-frame K    also write DIR/frame_K.vtp and a PNG of frame K's mesh
                       coloured by bits per coordinate with a colour bar,
                       DIR/frame_K_bits.png, at the run's camera and window
                       size
  --charts             write DIR/bus_bytes.png, lane_occupancy.png and
                       cycles.png (per frame, float32 vs fixed point)
                       Pictures and charts need an X display (VTK renders
                       off screen through one); without one the run says so,
                       writes everything else and exits 0: run it under
                       `xvfb-run -a vpsim run ...`
  --quiet              no per-frame lines
  --help               this text
)";
}

Status ParseRunOptions(int argc, const char* const* argv, RunOptions* options,
                       bool* help) {
  RunOptions o;
  *help = false;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      *help = true;
      return Status::Ok();
    }
    if (flag == "--quiet") {
      o.quiet = true;
      continue;
    }
    if (!flag.starts_with("-")) {
      if (!o.scene.empty()) {
        return Status::Error("vpsim run: a second scene " + flag + " (one at a time)");
      }
      o.scene = flag;
      continue;
    }
    o.flags_given.push_back(flag);
    if (flag == "--timing-only") {
      o.timing_only = true;
      continue;
    }
    if (flag == "--spatial") {
      o.spatial = true;
      continue;
    }
    if (flag == "--cull-even-if-costlier") {
      o.cull_even_if_costlier = true;
      continue;
    }
    if (flag == "--temporal") {
      o.temporal = true;
      continue;
    }
    if (flag == "--image-error") {
      o.image_error = true;
      continue;
    }
    if (flag == "--charts") {
      o.charts = true;
      continue;
    }
    if (i + 1 >= argc) return Status::Error("vpsim run: " + flag + " needs a value");
    const std::string value = argv[++i];
    Status s;
    if (flag == "--mesh") {
      o.mesh = value;
    } else if (flag == "--frames") {
      s = ParseInt(flag, value, 1, 1000000, &o.frames);
    } else if (flag == "--width") {
      s = ParseInt(flag, value, 1, VP_MAX_VIEWPORT_DIM, &o.width);
    } else if (flag == "--height") {
      s = ParseInt(flag, value, 1, VP_MAX_VIEWPORT_DIM, &o.height);
    } else if (flag == "--tolerance") {
      s = ParseDouble(flag, value, 1.0 / 65536, 1e6, &o.tolerance_px);
    } else if (flag == "--chip") {
      o.chip = value;
    } else if (flag == "--mode") {
      if (value != "uniform" && value != "float32" && value != "view-dependent") {
        s = Status::Error("vpsim run: --mode " + value +
                          ": expected uniform, view-dependent or float32");
      }
      o.mode = value;
    } else if (flag == "--fidelity") {
      Fidelity f;
      if (value != "fitted" && !ParseFidelity(value, &f).ok()) {
        s = Status::Error("vpsim run: --fidelity " + value +
                          ": expected approximate, cycle or fitted");
      }
      o.fidelity = value;
    } else if (flag == "--model") {
      o.model = value;
    } else if (flag == "--cull") {
      if (value != "none" && value != "frustum" && value != "backface" && value != "all") {
        s = Status::Error("vpsim run: --cull " + value +
                          ": expected none, frustum, backface or all");
      }
      o.cull = value;
    } else if (flag == "--bits") {
      s = ParseInt(flag, value, 2, 32, &o.bits);
    } else if (flag == "--fov") {
      s = ParseDouble(flag, value, 1, 179, &o.fov_degrees);
    } else if (flag == "--far-over-near") {
      s = ParseDouble(flag, value, 1.0001, 1e7, &o.far_over_near);
    } else if (flag == "--distance-scale") {
      s = ParseDouble(flag, value, 0.01, 1e6, &o.distance_scale);
    } else if (flag == "--out") {
      o.out_dir = value;
    } else if (flag == "--lights") {
      s = ParseInt(flag, value, 0, VP_MAX_LIGHTS_COUNT, &o.lights);
    } else if (flag == "--light-type") {
      if (value != "directional" && value != "point" && value != "spot") {
        s = Status::Error("vpsim run: --light-type " + value +
                          ": expected directional, point or spot");
      }
      o.light_type = value;
    } else if (flag == "--shininess") {
      s = ParseDouble(flag, value, 0, 128, &o.shininess);
    } else if (flag == "--specular") {
      s = ParseDouble(flag, value, 0, 1, &o.specular);
    } else if (flag == "--colour-bits") {
      s = ParseInt(flag, value, 1, 16, &o.colour_bits);
    } else if (flag == "--image-error-pictures") {
      s = ParseInt(flag, value, 0, 1000000, &o.image_error_picture_frame);
    } else if (flag == "--dump-frame") {
      s = ParseInt(flag, value, 0, 1000000, &o.dump_frame);
    } else if (flag == "--vtp-frame") {
      s = ParseInt(flag, value, 0, 1000000, &o.vtp_frame);
    } else if (flag == "--picture-frame") {
      s = ParseInt(flag, value, 0, 1000000, &o.picture_frame);
    } else {
      s = Status::Error("vpsim run: unknown option " + flag + " (see vpsim run --help)");
    }
    if (!s.ok()) return s;
  }
  if ((o.spatial || o.temporal) && o.mode != "view-dependent") {
    return Status::Error(std::string("vpsim run: ") + (o.spatial ? "--spatial" : "--temporal") +
                         " needs --mode view-dependent (mode is " + o.mode + ")");
  }
  if (o.image_error_picture_frame >= 0 && !o.image_error) {
    return Status::Error("vpsim run: --image-error-pictures needs --image-error");
  }
  if (o.image_error && o.timing_only) {
    return Status::Error("vpsim run: --image-error needs the output vertices, which "
                         "--timing-only does not store");
  }
  if (o.image_error && o.fidelity == "fitted") {
    return Status::Error("vpsim run: --image-error needs the output vertices, which the "
                         "fitted level does not compute (--fidelity fitted)");
  }
  if ((o.fidelity == "fitted") != !o.model.empty()) {
    return Status::Error(o.model.empty() ? "vpsim run: --fidelity fitted needs --model FILE"
                                         : "vpsim run: --model needs --fidelity fitted");
  }
  for (const auto& [flag, frame] : {std::pair<const char*, int>{"--vtp-frame", o.vtp_frame},
                                   {"--picture-frame", o.picture_frame}}) {
    if (frame < 0) continue;
    // A scene's frame count is in the file unless --frames says: RunScene
    // checks its range.
    if (o.scene.empty() && frame >= o.frames) {
      return Status::Error(std::string("vpsim run: ") + flag + " " + std::to_string(frame) +
                           ": the run has frames 0.." + std::to_string(o.frames - 1));
    }
    if (o.timing_only) {
      return Status::Error(std::string("vpsim run: ") + flag +
                           " needs the output vertices (not --timing-only)");
    }
    if (o.fidelity == "fitted") {
      return Status::Error(std::string("vpsim run: ") + flag +
                           " needs the output vertices, which the fitted level does not "
                           "compute (--fidelity fitted)");
    }
  }
  if (o.charts && !o.scene.empty()) {
    return Status::Error("vpsim run: --charts: not with a scene file (" + o.scene +
                         "); vpsim plot frames DIR/frames.csv draws its charts");
  }
  *options = o;
  return Status::Ok();
}

Status Run(const RunOptions& options, RunResult* result) {
  const bool fitted = options.fidelity == "fitted";
  if (!options.scene.empty()) return RunScene(options, result);
  const std::string mesh_path =
      options.mesh.empty() ? DataDir() + "/" + kDefaultMesh : options.mesh;
  Mesh mesh;
  if (Status s = LoadMesh(mesh_path, &mesh); !s.ok()) return s;

  ChipConfig config;
  if (Status s = ResolveChipConfig(options.chip, ConfigsDir(), &config); !s.ok()) {
    return s;
  }
  // ResolveChipConfig has checked the name or file; the context reads the
  // same file.
  const bool is_path = options.chip.find('/') != std::string::npos ||
                       options.chip.ends_with(".cfg");
  const std::string config_path =
      is_path ? options.chip : ConfigsDir() + "/" + options.chip + ".cfg";
  Fidelity fidelity = Fidelity::kApproximate;
  if (fitted) {
    if (options.model.empty()) return Status::Error("vpsim run: --fidelity fitted needs --model");
  } else if (Status s = ParseFidelity(options.fidelity, &fidelity); !s.ok()) {
    return Status::Error("vpsim run: --" + s.message());
  }
  const bool cycle = fidelity == Fidelity::kCycle;
  const char* fidelity_name = fitted ? "fitted" : ToString(fidelity);
  char error[1024] = "";
  VPcontext* context = vpCreateContextFromConfig(config_path.c_str(), error, sizeof error);
  if (context == nullptr) return Status::Error(error);
  vpMakeCurrent(context);
  if (fitted) {
    if (Status s = UseFittedLevel(context, options.model); !s.ok()) {
      vpDestroyContext(context);
      return Status::Error("vpsim run: --model: " + s.message());
    }
  }
  vpHint(VP_FIDELITY_HINT, cycle ? VP_CYCLE_FIDELITY : VP_APPROXIMATE_FIDELITY);
  vpHint(VP_OUTPUT_HINT, options.timing_only ? VP_TIMING_ONLY : VP_FULL_OUTPUT);

  result->mesh = mesh_path;
  result->vertices = mesh.vertex_count();
  result->triangles = mesh.triangle_count();
  result->frames.clear();
  result->vertex_frame = -1;
  result->vertex_data = viz::FrameVertexData();
  result->viz_files.clear();
  result->picture_message.clear();
  result->vtp_write_seconds = 0;

  // Static geometry in buffer objects: the driver normalises it once.
  VPuint buffers[2];
  vpGenBuffers(2, buffers);
  vpBindBuffer(VP_ARRAY_BUFFER, buffers[0]);
  vpBufferData(VP_ARRAY_BUFFER, VPsizeiptr(mesh.positions.size() * sizeof(float)),
               mesh.positions.data(), VP_STATIC_DRAW);
  vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, buffers[1]);
  vpBufferData(VP_ELEMENT_ARRAY_BUFFER, VPsizeiptr(mesh.indices.size() * sizeof(uint32_t)),
               mesh.indices.data(), VP_STATIC_DRAW);
  vpEnableClientState(VP_VERTEX_ARRAY);
  vpVertexPointer(3, VP_FLOAT, 0, nullptr);
  vpViewport(0, 0, options.width, options.height);
  vpHint(VP_PRECISION_MODE, options.mode == "float32"          ? VP_FLOAT32
                            : options.mode == "view-dependent" ? VP_VIEW_DEPENDENT
                                                               : VP_UNIFORM_FIXED);
  vpPrecisionf(VP_SCREEN_TOLERANCE, float(options.tolerance_px));
  vpPrecisioni(VP_VERTEX_BITS, options.bits);
  vpPrecisioni(VP_SPATIAL_COHERENCE, options.spatial ? 1 : 0);
  const bool cull_frustum = options.cull == "frustum" || options.cull == "all";
  const bool cull_faces = options.cull == "backface" || options.cull == "all";
  vpPrecisioni(VP_NODE_CULLING, (cull_frustum ? VP_NODE_CULL_FRUSTUM : 0) |
                                    (cull_faces ? VP_NODE_CULL_BACK_FACE : 0) |
                                    (options.cull_even_if_costlier ? VP_NODE_CULL_EVEN_IF_COSTLIER : 0));
  if (cull_faces) vpEnable(VP_CULL_FACE);
  vpPrecisioni(VP_COLOR_BITS, options.colour_bits);
  vpPrecisioni(VP_TEMPORAL_COHERENCE, options.temporal ? 1 : 0);
  // The message first: vpGetError clears it.
  if (const std::string message = vpGetErrorMessage();
      vpGetError() != VP_NO_ERROR) {
    vpDestroyContext(context);
    return Status::Error("vpsim run: setting up the context failed: " + message);
  }

  analysis::ReferencePipeline reference;
  reference.Viewport(0, 0, options.width, options.height);
  // The driver's normalisation of the buffer, for the representation limit.
  BoundingCube cube;
  if (Status s = ComputeBoundingCube(mesh.positions.data(), 3, mesh.vertex_count(), &cube);
      !s.ok()) {
    vpDestroyContext(context);
    return Status::Error("vpsim run: " + mesh_path + ": " + s.message());
  }

  double center[3];
  const double radius = BoundingRadius(mesh, center);
  const double aspect = double(options.width) / options.height;
  const double half_fov = options.fov_degrees * std::numbers::pi / 360.0;
  const double distance = options.distance_scale * radius / std::sin(half_fov);
  const double near_plane = std::max(distance - radius, distance * 1e-3) * 0.5;
  const double far_plane = near_plane * options.far_over_near;
  const double top = near_plane * std::tan(half_fov), right = top * aspect;

  // Lighting: lights in eye space (set with an identity modelview, so they
  // move with the camera), the mesh's normals from a static buffer.
  LightingState lighting;
  if (options.lights > 0) {
    vpBindBuffer(VP_ARRAY_BUFFER, buffers[0]);
    // Positions then normals in the one static buffer.
    std::vector<float> both(mesh.positions);
    both.insert(both.end(), mesh.normals.begin(), mesh.normals.end());
    vpBufferData(VP_ARRAY_BUFFER, VPsizeiptr(both.size() * sizeof(float)), both.data(),
                 VP_STATIC_DRAW);
    vpVertexPointer(3, VP_FLOAT, 0, nullptr);
    vpNormalPointer(VP_FLOAT, 0,
                    reinterpret_cast<const void*>(mesh.positions.size() * sizeof(float)));
    vpEnableClientState(VP_NORMAL_ARRAY);
    vpMatrixMode(VP_MODELVIEW);
    vpLoadIdentity();
    lighting.lighting = true;
    lighting.normalize = true;
    for (int i = 0; i < options.lights; ++i) {
      LightSourceState& l = lighting.lights[size_t(i)];
      const double a = 2 * std::numbers::pi * i / options.lights;
      const double grey = 0.9 / options.lights + 0.1;
      l.enabled = true;
      l.diffuse = {grey, grey * 0.95, grey * 0.9, 1};
      l.specular = {grey, grey, grey, 1};
      l.ambient = {0.05, 0.05, 0.05, 1};
      if (options.light_type == "directional") {
        l.position = {std::cos(a), std::sin(a), 1.5, 0};
      } else {
        // Beside the camera, 2 radii off the view axis.
        l.position = {2 * radius * std::cos(a), 2 * radius * std::sin(a), -distance + 2 * radius, 1};
        l.linear_attenuation = 0.1 / radius;
        if (options.light_type == "spot") {
          double d[3] = {-l.position[0], -l.position[1], -distance - l.position[2]};
          const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
          l.spot_direction = {d[0] / len, d[1] / len, d[2] / len};
          l.spot_cutoff = 45;
          l.spot_exponent = 8;
        }
      }
      const VPenum light = VP_LIGHT0 + VPenum(i);
      const float pos[4] = {float(l.position[0]), float(l.position[1]), float(l.position[2]),
                            float(l.position[3])};
      auto f4 = [](const std::array<double, 4>& v) {
        return std::array<float, 4>{float(v[0]), float(v[1]), float(v[2]), float(v[3])};
      };
      // The reference gets exactly the floats the API got.
      for (int k = 0; k < 4; ++k) l.position[size_t(k)] = pos[k];
      const auto dif = f4(l.diffuse), spe = f4(l.specular), amb = f4(l.ambient);
      for (int k = 0; k < 4; ++k) {
        l.diffuse[size_t(k)] = dif[size_t(k)];
        l.specular[size_t(k)] = spe[size_t(k)];
        l.ambient[size_t(k)] = amb[size_t(k)];
      }
      vpLightfv(light, VP_POSITION, pos);
      vpLightfv(light, VP_DIFFUSE, dif.data());
      vpLightfv(light, VP_SPECULAR, spe.data());
      vpLightfv(light, VP_AMBIENT, amb.data());
      const float dir[3] = {float(l.spot_direction[0]), float(l.spot_direction[1]),
                            float(l.spot_direction[2])};
      for (int k = 0; k < 3; ++k) l.spot_direction[size_t(k)] = dir[k];
      vpLightfv(light, VP_SPOT_DIRECTION, dir);
      vpLightf(light, VP_SPOT_CUTOFF, float(l.spot_cutoff));
      vpLightf(light, VP_SPOT_EXPONENT, float(l.spot_exponent));
      l.linear_attenuation = float(l.linear_attenuation);
      vpLightf(light, VP_LINEAR_ATTENUATION, float(l.linear_attenuation));
      vpEnable(light);
    }
    const float spec[4] = {float(options.specular), float(options.specular),
                           float(options.specular), 1};
    lighting.front.specular = {spec[0], spec[1], spec[2], 1};
    lighting.front.shininess = float(options.shininess);
    vpMaterialfv(VP_FRONT, VP_SPECULAR, spec);
    vpMaterialf(VP_FRONT, VP_SHININESS, float(options.shininess));
    vpEnable(VP_NORMALIZE);
    vpEnable(VP_LIGHTING);
    // The message first: vpGetError clears it.
    if (const std::string message = vpGetErrorMessage();
        vpGetError() != VP_NO_ERROR) {
      vpDestroyContext(context);
      return Status::Error("vpsim run: setting up the lights failed: " + message);
    }
  }

  const bool write = !options.out_dir.empty();
  if (write && !MakeDir(options.out_dir)) {
    vpDestroyContext(context);
    return Status::Error("vpsim run: cannot create output folder " + options.out_dir +
                         ": " + std::strerror(errno));
  }
  std::ofstream csv;
  if (write) {
    csv.open(options.out_dir + "/frames.csv");
    csv << "frame,draws,vertices,clipped,bus_bytes,float32_bus_bytes,bus_bytes_ratio,"
           "lane_occupancy,bit_utilisation,bits_per_coordinate,frame_cycles,"
           "float32_frame_cycles,speedup,max_error_px,rms_error_px,violations,"
           "object_rms,object_max,max_depth_error,kept_bits,limit_bits,image_rms\n";
  }
  if (!options.quiet) {
    std::printf("vpsim run: %s, %zu vertices, %zu triangles, chip %s, %dx%d, tolerance %g px, "
                "fidelity %s\n",
                mesh_path.c_str(), mesh.vertex_count(), mesh.triangle_count(),
                config.name.c_str(), options.width, options.height, options.tolerance_px,
                fidelity_name);
    std::printf("%5s %10s %10s %6s %6s %6s %10s %10s %7s %9s %6s", "frame", "bytes_f32",
                "bytes_fix", "ratio", "lanes", "bits", "cycles_f32", "cycles_fix",
                "speedup", "max_px", "viol");
    if (cycle) std::printf(" %10s %8s %10s", "cyc_approx", "diff_%", "bottleneck");
    if (options.lights > 0) std::printf(" %10s %10s %7s %8s", "lit_f32", "lit_fix", "lit_x", "col_lsb");
    if (options.image_error) std::printf(" %9s", "img_rms");
    std::printf("\n");
  }
  std::unique_ptr<analysis::ImageErrorMeter> meter;
  if (options.image_error) {
    meter = std::make_unique<analysis::ImageErrorMeter>(options.width, options.height);
    if (!meter->available()) {
      std::fprintf(stderr, "vpsim run: image-space error unavailable: %s\n",
                   meter->unavailable_reason().c_str());
    }
  }

  std::vector<analysis::WindowVertex> ref_out;
  std::vector<VPoutputvertex> chip_out;
  std::vector<analysis::ChipVertex> chip_aligned;
  std::vector<std::array<double, 4>> ref_colour;
  analysis::FrameVertices pictures;
  for (int frame = 0; frame < options.frames; ++frame) {
    const CameraPose pose = OrbitPose(center, distance, 0.35, frame, options.frames);
    double view[16];
    LookAt(pose, view);
    // The same calls to the chip's API and to the reference.
    vpMatrixMode(VP_PROJECTION);
    vpLoadIdentity();
    vpFrustum(-right, right, -top, top, near_plane, far_plane);
    vpMatrixMode(VP_MODELVIEW);
    vpLoadMatrixd(view);
    reference.MatrixMode(analysis::MatrixStack::kProjection);
    reference.LoadIdentity();
    reference.Frustum(-right, right, -top, top, near_plane, far_plane);
    reference.MatrixMode(analysis::MatrixStack::kModelview);
    reference.LoadMatrix(view);

    const int vertex_frame =
        options.picture_frame >= 0 ? options.picture_frame : options.vtp_frame;
    SetVertexPlanRecording(frame == vertex_frame || frame == options.vtp_frame);
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = ThreadCpuSeconds();
    vpDrawElements(VP_TRIANGLES, VPsizei(mesh.indices.size()), VP_UNSIGNED_INT, nullptr);
    vpSwapBuffers();
    const double simulator_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double cpu_seconds = ThreadCpuSeconds() - cpu_start;
    // The message first: vpGetError clears it.
    if (const std::string message = vpGetErrorMessage();
        vpGetError() != VP_NO_ERROR) {
      vpDestroyContext(context);
      return Status::Error("vpsim run: frame " + std::to_string(frame) + ": " + message);
    }

    FrameResult fr;
    fr.frame = frame;
    fr.simulator_seconds = simulator_seconds;
    fr.simulator_cpu_seconds = cpu_seconds;
    vpGetFrameStats(&fr.stats);
    const VPuint stat_count = vpGetStatCount();
    int bottleneck = -1;
    for (VPuint i = 0; i < stat_count; ++i) {
      VPstatinfo info;
      vpGetStat(i, &info);
      fr.all_stats.emplace_back(std::string(info.group) + "." + info.name, info.value);
      if (std::string(info.group) == "cycle_model") {
        if (std::string(info.name) == "approximate_frame_cycles") {
          fr.approximate_frame_cycles = uint64_t(info.value);
        } else if (std::string(info.name) == "bottleneck_stage") {
          bottleneck = int(info.value);
        }
      }
    }
    if (options.timing_only || fitted) {
      fr.error = analysis::ScreenError();
    } else {
    reference.Transform(mesh.positions.data(), mesh.vertex_count(), &ref_out);
    const VPuint n = vpGetOutputVertexCount();
    chip_out.resize(n);
    vpReadOutputVertices(0, n, chip_out.data());
    // Align the chip's output with the reference by source vertex; vertices
    // the draw did not send (culled nodes) stay flagged clipped.
    chip_aligned.assign(mesh.vertex_count(), analysis::ChipVertex{0, 0, 0, 0, true});
    for (const VPoutputvertex& v : chip_out) {
      chip_aligned[v.vertex] = {v.x, v.y, v.z, v.w, v.clipped != 0};
    }
    fr.error = analysis::CompareScreen(ref_out, chip_aligned.data(), chip_aligned.size(),
                                       options.width, options.height, 0.0, 1.0,
                                       options.tolerance_px);
    {
      double bits = 0, kept = 0;
      for (const VPoutputvertex& v : chip_out) {
        if (v.clipped != 0) continue;
        bits += v.bits == 0 ? 32 : v.bits;
        ++kept;
      }
      fr.kept_bits = kept > 0 ? bits / kept : 0.0;
      const glm::dmat4 clip_from_object = reference.ClipFromObject();
      double m[16];
      for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) m[4 * c + r] = clip_from_object[c][r];
      }
      fr.limit_bits = analysis::MeanRepresentationLimit(m, cube.half_extent, options.width,
                                                        options.height, options.tolerance_px,
                                                        mesh.positions.data(),
                                                        mesh.vertex_count())
                          .mean_bits;
    }
    // Eye-space positions and normals of the client's float vertices through
    // the frame's modelview: computed once, read by the reference colours
    // (image error) and by the colour check.
    std::vector<std::array<double, 6>> eye_normal;
    if (options.lights > 0) {
      double normal_matrix[9];
      analysis::ReferenceNormalMatrix(view, false, normal_matrix);
      eye_normal.resize(mesh.vertex_count());
      for (size_t i = 0; i < mesh.vertex_count(); ++i) {
        const float* p = &mesh.positions[3 * i];
        const float* nn = &mesh.normals[3 * i];
        for (int r = 0; r < 3; ++r) {
          eye_normal[i][size_t(r)] =
              view[r] * p[0] + view[4 + r] * p[1] + view[8 + r] * p[2] + view[12 + r];
          eye_normal[i][size_t(3 + r)] = normal_matrix[r] * nn[0] +
                                         normal_matrix[3 + r] * nn[1] +
                                         normal_matrix[6 + r] * nn[2];
        }
      }
    }
    const double white[4] = {1, 1, 1, 1};
    if (meter) {
      // Reference colours: lit at the client's float positions and normals,
      // or the current colour (GL's initial white) when lighting is off.
      ref_colour.assign(mesh.vertex_count(), {1, 1, 1, 1});
      for (size_t i = 0; i < eye_normal.size(); ++i) {
        analysis::LightVertexReference(lighting, eye_normal[i].data(), eye_normal[i].data() + 3,
                                       white, ref_colour[i].data());
      }
    }
    if (options.lights > 0) {
      for (const VPoutputvertex& v : chip_out) {
        const std::array<double, 6>& en = eye_normal[size_t(v.vertex)];
        // Within 1 LSB of GL's colour, either side of a switch within the
        // branch margin (analysis/lighting_reference.h, ColourErrorLsb).
        const double got[4] = {v.r, v.g, v.b, v.a};
        const double worst = analysis::ColourErrorLsb(lighting, en.data(), en.data() + 3, white,
                                                      got, options.colour_bits);
        fr.max_colour_lsb = std::max(fr.max_colour_lsb, worst);
        if (worst > 1) ++fr.colour_violations;
      }
    }
    if (meter) {
      // Both pictures index for index by source vertex; a vertex the chip
      // did not output (culled) is not drawable.
      const size_t count = mesh.vertex_count();
      pictures.chip.assign(count, analysis::RasterVertex{});
      pictures.reference.assign(count, analysis::RasterVertex{});
      pictures.drawable.assign(count, 0);
      for (size_t i = 0; i < count; ++i) {
        analysis::RasterVertex& r = pictures.reference[i];
        r = {ref_out[i].x, ref_out[i].y, ref_out[i].z,
             {ref_colour[i][0], ref_colour[i][1], ref_colour[i][2]}};
        pictures.drawable[i] = ref_out[i].inside && !chip_aligned[i].clipped ? 1 : 0;
      }
      for (const VPoutputvertex& v : chip_out) {
        pictures.chip[v.vertex] = {v.x, v.y, v.z, {v.r, v.g, v.b}};
      }
      fr.image_error = meter->Measure(pictures, mesh.indices);
      if (write && frame == options.image_error_picture_frame && meter->available()) {
        if (Status s = WriteImageErrorPictures(*meter, options.out_dir, frame, options.width,
                                               options.height);
            !s.ok()) {
          vpDestroyContext(context);
          return s;
        }
      }
    }
    }
    if (frame == vertex_frame || frame == options.vtp_frame) {
      if (Status vs = WriteVertexFrame(options, mesh, ref_out, chip_out, frame,
                                       frame == vertex_frame, write, result);
          !vs.ok()) {
        vpDestroyContext(context);
        return vs;
      }
    }
    const VPframestats& s = fr.stats;
    if (!options.quiet) {
      std::printf("%5d %10llu %10llu %6.3f %6.3f %6.2f %10llu %10llu %7.3f %9.4f %6llu",
                  frame, (unsigned long long)s.float32_bus_bytes,
                  (unsigned long long)s.bus_bytes, s.bus_bytes_ratio, s.lane_occupancy,
                  s.bits_per_coordinate, (unsigned long long)s.float32_frame_cycles,
                  (unsigned long long)s.frame_cycles, s.speedup, fr.error.max_px,
                  (unsigned long long)fr.error.over_tolerance);
      if (cycle) {
        const double diff =
            s.frame_cycles == 0 ? 0.0
                                : 100.0 * (double(fr.approximate_frame_cycles) -
                                           double(s.frame_cycles)) /
                                      double(s.frame_cycles);
        std::printf(" %10llu %+8.3f %10s", (unsigned long long)fr.approximate_frame_cycles,
                    diff,
                    bottleneck >= 0 ? ToString(static_cast<Stage>(bottleneck)) : "-");
      }
      if (options.lights > 0) {
        std::printf(" %10llu %10llu %7.3f %8.3f", (unsigned long long)s.float32_lighting_issues,
                    (unsigned long long)s.lighting_issues,
                    s.lighting_issues == 0 ? 0.0
                                           : double(s.float32_lighting_issues) /
                                                 double(s.lighting_issues),
                    fr.max_colour_lsb);
      }
      if (meter) {
        if (fr.image_error.available) {
          std::printf(" %9.3e", fr.image_error.rms);
        } else {
          std::printf(" %9s", "n/a");
        }
      }
      std::printf("\n");
    }
    if (write) {
      csv << frame << ',' << s.draws << ',' << s.vertices << ',' << s.clipped_vertices << ','
          << s.bus_bytes << ',' << s.float32_bus_bytes << ',' << s.bus_bytes_ratio << ','
          << s.lane_occupancy << ',' << s.bit_utilisation << ',' << s.bits_per_coordinate
          << ',' << s.frame_cycles << ',' << s.float32_frame_cycles << ',' << s.speedup
          << ',' << fr.error.max_px << ',' << fr.error.rms_px << ','
          << fr.error.over_tolerance << ',' << fr.error.object_rms << ','
          << fr.error.object_max << ',' << fr.error.max_depth_error << ',' << fr.kept_bits
          << ',' << fr.limit_bits << ',';
      // Empty when not measured or unavailable: never a number that was not.
      if (fr.image_error.available) csv << fr.image_error.rms;
      csv << '\n';
    }
    if (write && frame == options.dump_frame && !options.timing_only && !fitted) {
      std::ofstream vertices(options.out_dir + "/frame_" + std::to_string(frame) +
                             "_vertices.csv");
      vertices << "index,chip_x,chip_y,chip_z,ref_x,ref_y,ref_z,error_px,clipped\n";
      vertices.precision(17);
      for (size_t i = 0; i < ref_out.size(); ++i) {
        const analysis::ChipVertex& c = chip_aligned[i];
        const double err = std::hypot(c.x - ref_out[i].x, c.y - ref_out[i].y);
        vertices << i << ',' << c.x << ',' << c.y << ',' << c.z << ',' << ref_out[i].x
                 << ',' << ref_out[i].y << ',' << ref_out[i].z << ','
                 << (c.clipped ? 0.0 : err) << ',' << (c.clipped ? 1 : 0) << '\n';
      }
      std::ofstream frame_json(options.out_dir + "/frame_" + std::to_string(frame) + ".json");
      JsonWriter json(frame_json);
      json.BeginObject();
      double m[16];
      vpGetDoublev(VP_MODELVIEW_MATRIX, m);
      json.Field("modelview_column_major", m, 16);
      vpGetDoublev(VP_PROJECTION_MATRIX, m);
      json.Field("projection_column_major", m, 16);
      const double viewport[4] = {0, 0, double(options.width), double(options.height)};
      json.Field("viewport", viewport, 4);
      const double depth[2] = {0, 1};
      json.Field("depth_range", depth, 2);
      json.EndObject();
    }
    result->frames.push_back(fr);
  }

  if (write) {
    std::ofstream out(options.out_dir + "/frames.json");
    JsonWriter json(out);
    json.BeginObject();
    json.Field("mesh", mesh_path);
    json.Field("vertices", uint64_t(mesh.vertex_count()));
    json.Field("triangles", uint64_t(mesh.triangle_count()));
    json.Field("chip", config.name);
    json.Field("width", uint64_t(options.width));
    json.Field("height", uint64_t(options.height));
    json.Field("tolerance_px", options.tolerance_px);
    json.Field("mode", options.mode);
    json.Field("cull", options.cull);
    json.Field("cull_even_if_costlier", uint64_t(options.cull_even_if_costlier ? 1 : 0));
    json.Field("fidelity", options.fidelity);
    json.Field("timing_only", options.timing_only);
    json.Key("frames");
    json.BeginArray();
    for (const FrameResult& fr : result->frames) {
      json.BeginObject();
      json.Field("frame", uint64_t(fr.frame));
      WriteStatsJson(json, fr.stats);
      json.Field("max_error_px", fr.error.max_px);
      json.Field("rms_error_px", fr.error.rms_px);
      json.Field("violations", fr.error.over_tolerance);
      json.Field("object_rms", fr.error.object_rms);
      json.Field("object_max", fr.error.object_max);
      json.Field("simulator_seconds", fr.simulator_seconds);
      json.Field("simulator_cpu_seconds", fr.simulator_cpu_seconds);
      json.Field("kept_bits", fr.kept_bits);
      json.Field("limit_bits", fr.limit_bits);
      if (cycle) json.Field("approximate_frame_cycles", fr.approximate_frame_cycles);
      if (options.lights > 0) {
        json.Field("max_colour_lsb", fr.max_colour_lsb);
        json.Field("colour_violations", fr.colour_violations);
      }
      if (options.image_error) WriteImageErrorJson(fr.image_error, &json);
      json.Key("stats");
      json.BeginObject();
      for (const auto& [name, value] : fr.all_stats) json.Field(name, value);
      json.EndObject();
      json.EndObject();
    }
    json.EndArray();
    json.EndObject();
  }
  vpDestroyContext(context);
  if (write && options.charts) {
    if (Status cs = WriteRunCharts(*result, options.mode, options.out_dir, &result->viz_files);
        !cs.ok()) {
      std::string why;
      if (viz::DisplayAvailable(&why)) return cs;
      result->picture_message = "vpsim run: charts not written: " + viz::NoDisplayMessage(why);
      std::fprintf(stderr, "%s\n", result->picture_message.c_str());
    }
  }
  if (options.lights > 0 && !options.quiet) {
    // Figure 8's figures over the run. The timing models have no lighting
    // stage on this branch yet, so the T&L estimate adds the lighting unit's
    // issues at one per cycle to the frame cycles (a lighting stage that does
    // not overlap the others: an upper bound on its cost).
    double f32 = 0, fix = 0, f32_cycles = 0, fix_cycles = 0, worst = 0;
    uint64_t colour_violations = 0;
    for (const FrameResult& f : result->frames) {
      f32 += double(f.stats.float32_lighting_issues);
      fix += double(f.stats.lighting_issues);
      f32_cycles += double(f.stats.float32_frame_cycles);
      fix_cycles += double(f.stats.frame_cycles);
      worst = std::max(worst, f.max_colour_lsb);
      colour_violations += f.colour_violations;
    }
    std::printf("lighting: %d %s lights, issues float32 %.0f fixed %.0f (x%.3f), T&L with "
                "lighting at 1 issue/cycle x%.3f, max colour error %.3f LSB, %llu over 1 LSB\n",
                options.lights, options.light_type.c_str(), f32, fix, fix > 0 ? f32 / fix : 0.0,
                fix_cycles + fix > 0 ? (f32_cycles + f32) / (fix_cycles + fix) : 0.0, worst,
                (unsigned long long)colour_violations);
  }
  if (!options.quiet) {
    if (fitted) {
      std::printf("%zu frames; screen error not measured: the fitted level computes no "
                  "vertices\n",
                  result->frames.size());
    } else {
      std::printf("%zu frames, %llu violations, max error %.4f px\n", result->frames.size(),
                  (unsigned long long)result->total_violations(), result->max_error_px());
    }
    double seconds = 0, cycles = 0, worst = 0, sum = 0, kept_bits = 0, limit_bits = 0;
    std::vector<double> diffs;
    for (const FrameResult& f : result->frames) {
      kept_bits += f.kept_bits;
      limit_bits += f.limit_bits;
      seconds += f.simulator_seconds;
      cycles += double(f.stats.frame_cycles);
      if (cycle && f.stats.frame_cycles > 0) {
        const double d = 100.0 *
                         (double(f.approximate_frame_cycles) - double(f.stats.frame_cycles)) /
                         double(f.stats.frame_cycles);
        sum += d;
        worst = std::fabs(d) > std::fabs(worst) ? d : worst;
        diffs.push_back(d);
      }
    }
    std::sort(diffs.begin(), diffs.end());
    const double frames = double(std::max<size_t>(result->frames.size(), 1));
    std::printf("fidelity %s: mean frame cycles %.0f, simulator %.3f ms per frame (draw to "
                "swap, arithmetic included)\n",
                fidelity_name, cycles / frames, 1e3 * seconds / frames);
    if (!fitted) {
      std::printf("bits per coordinate of the kept vertices: sent %.2f, representation-only "
                  "limit %.2f (mean over frames)\n",
                  kept_bits / frames, limit_bits / frames);
    }
    if (meter) PrintImageErrorSummary(*meter, result->frames);
    if (cycle) {
      std::printf("approximate vs cycle frame cycles: mean %+.3f%%, worst %+.3f%%\n",
                  sum / frames, worst);
      if (!diffs.empty()) {
        // The lower median for an even count: a value some frame had.
        std::printf("approximate vs cycle over %zu frames: min %+.3f%%, median %+.3f%%, "
                    "max %+.3f%%\n",
                    diffs.size(), diffs.front(), diffs[(diffs.size() - 1) / 2], diffs.back());
      }
    }
  }
  return Status::Ok();
}

}  // namespace vpsim
