#include "tools/scene_run.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <numbers>

#include "analysis/image_error.h"
#include "analysis/lighting_reference.h"
#include "analysis/reference_pipeline.h"
#include "api/context.h"
#include "chip_model/chip_config.h"
#include "chip_model/fidelity.h"
#include "core/cpu_clock.h"
#include "core/lighting_state.h"
#include "tools/fitted_context.h"
#include "tools/image_error_output.h"
#include "tools/json_writer.h"
#include "tools/vertex_frame.h"
#include "workloads/scene.h"

namespace vpsim {
namespace {

using Matrix = std::array<double, 16>;

Matrix ComposeMatrices(const Matrix& a, const Matrix& b) {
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

// gluLookAt's view matrix (workloads/camera_path.h), as a Matrix.
Matrix ViewMatrix(const CameraPose& pose) {
  Matrix m{};
  LookAt(pose, m.data());
  return m;
}

// One draw of the vertex frame onto the frame's world-space mesh: its
// vertices through the object's model matrix, its triangles renumbered, and
// its per-vertex data (viz/frame_data.h) from the draw's slice of the
// chip's output and the driver's plan of the draw (null: none kept).
Status AppendDrawVertexData(const Mesh& mesh, const Matrix& model,
                            const std::vector<analysis::WindowVertex>& reference,
                            const VPoutputvertex* output, size_t output_count,
                            const DrawVertexPlan* plan,
                            std::vector<float>* positions,
                            std::vector<uint32_t>* indices,
                            viz::FrameVertexData* data) {
  // BuildFrameVertexData reads one draw's output: this draw's, as draw 0.
  std::vector<VPoutputvertex> slice(output, output + output_count);
  for (VPoutputvertex& v : slice) v.draw = 0;
  viz::FrameVertexData draw_data;
  if (Status s = viz::BuildFrameVertexData(mesh.vertex_count(), slice.data(),
                                           slice.size(), reference.data(),
                                           plan, &draw_data);
      !s.ok()) {
    return s;
  }
  const size_t base = positions->size() / 3;
  if (base + mesh.vertex_count() > UINT32_MAX) {
    return Status::Error("the frame's meshes have more than 2^32 - 1 vertices "
                         "in all, more than a .vtp index holds");
  }
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    const float* p = &mesh.positions[3 * v];
    for (int row = 0; row < 3; ++row) {
      positions->push_back(float(model[size_t(row)] * p[0] +
                                 model[size_t(4 + row)] * p[1] +
                                 model[size_t(8 + row)] * p[2] +
                                 model[size_t(12 + row)]));
    }
  }
  for (const uint32_t i : mesh.indices) indices->push_back(uint32_t(base) + i);
  auto append = [](auto* to, const auto& from) {
    to->insert(to->end(), from.begin(), from.end());
  };
  append(&data->bits, draw_data.bits);
  append(&data->planned_bits, draw_data.planned_bits);
  append(&data->error_px, draw_data.error_px);
  append(&data->cull_reason, draw_data.cull_reason);
  append(&data->octree_level, draw_data.octree_level);
  return Status::Ok();
}

// The chip configuration file the context reads: a shipped name under
// ConfigsDir() or the scene's (already resolved) path.
std::string ConfigPath(const std::string& chip) {
  const bool is_path =
      chip.find('/') != std::string::npos || chip.ends_with(".cfg");
  return is_path ? chip : ConfigsDir() + "/" + chip + ".cfg";
}

// What the API got: every lighting value is sent as a float, so the
// reference lights with the same floats widened to double.
std::array<double, 4> AsSent(const std::array<double, 4>& v) {
  return {double(float(v[0])), double(float(v[1])), double(float(v[2])),
          double(float(v[3]))};
}

void SendMaterial(const SceneMaterial& m) {
  const auto send = [](VPenum pname, const std::array<double, 4>& v) {
    const float f[4] = {float(v[0]), float(v[1]), float(v[2]), float(v[3])};
    vpMaterialfv(VP_FRONT, pname, f);
  };
  send(VP_AMBIENT, m.ambient);
  send(VP_DIFFUSE, m.diffuse);
  send(VP_SPECULAR, m.specular);
  send(VP_EMISSION, m.emission);
  vpMaterialf(VP_FRONT, VP_SHININESS, float(m.shininess));
}

MaterialState ReferenceMaterial(const SceneMaterial& m) {
  MaterialState r;
  r.ambient = AsSent(m.ambient);
  r.diffuse = AsSent(m.diffuse);
  r.specular = AsSent(m.specular);
  r.emission = AsSent(m.emission);
  r.shininess = double(float(m.shininess));
  return r;
}

// The chip's colours of one draw's output vertices against the double
// reference lit at the client's float positions and normals (eye space
// through the draw's modelview and its normal matrix). The contract is 1 LSB
// of the colour bits, the lighting unit's guarantee
// (chip_model/lighting_unit.h, PlanLightingPrecision): its lit value is
// within 1/2 LSB before the final rounding, which adds at most 1/2 LSB; the
// reference is exact to double rounding. Counts into fr: the worst error in
// LSB and the vertices over 1.
// A mesh vertex's eye-space position and (untransformed-length) normal, as
// the reference lights it.
void EyePositionAndNormal(const Matrix& modelview, const double normal_matrix[9],
                          const Mesh& mesh, size_t vertex, double eye[3],
                          double normal[3]) {
  const float* p = &mesh.positions[3 * vertex];
  const float* nn = &mesh.normals[3 * vertex];
  for (int r = 0; r < 3; ++r) {
    eye[r] = modelview[size_t(r)] * p[0] + modelview[size_t(4 + r)] * p[1] +
             modelview[size_t(8 + r)] * p[2] + modelview[size_t(12 + r)];
    normal[r] = normal_matrix[r] * nn[0] + normal_matrix[3 + r] * nn[1] +
                normal_matrix[6 + r] * nn[2];
  }
}

void CheckColours(const LightingState& lighting, const Matrix& modelview,
                  const Mesh& mesh, const VPoutputvertex* out, size_t count,
                  int colour_bits, FrameResult* fr) {
  double normal_matrix[9];
  analysis::ReferenceNormalMatrix(modelview.data(), lighting.rescale_normal,
                                  normal_matrix);
  const double white[4] = {1, 1, 1, 1};  // no colour array: GL's current
  for (size_t i = 0; i < count; ++i) {
    const VPoutputvertex& v = out[i];
    double eye[3], normal[3];
    EyePositionAndNormal(modelview, normal_matrix, mesh, v.vertex, eye, normal);
    // Either side of a switch within the branch margin is accepted
    // (analysis/lighting_reference.h, ColourErrorLsb).
    const double got[4] = {v.r, v.g, v.b, v.a};
    const double worst =
        analysis::ColourErrorLsb(lighting, eye, normal, white, got, colour_bits);
    fr->max_colour_lsb = std::max(fr->max_colour_lsb, worst);
    if (worst > 1) ++fr->colour_violations;
  }
}

// One draw's vertices for the image-space error's pictures
// (analysis/image_error.h), appended to the frame's: the reference's window
// positions and colours (lit by the reference at the client's positions
// and normals with the draw's material already in *lighting, or GL's
// current white when unlit), the chip's output vertices and colours, and
// the draw's triangles renumbered. A vertex is drawable when inside per the
// reference and not clipped by the chip (`aligned`, by source vertex).
void AppendDrawPictures(const LightingState* lighting, const Matrix& modelview,
                        const Mesh& mesh,
                        const std::vector<analysis::WindowVertex>& reference,
                        const std::vector<analysis::ChipVertex>& aligned,
                        const VPoutputvertex* output, size_t output_count,
                        analysis::FrameVertices* pictures,
                        std::vector<uint32_t>* indices) {
  const size_t base = pictures->reference.size();
  const size_t n = mesh.vertex_count();
  double normal_matrix[9];
  if (lighting != nullptr) {
    analysis::ReferenceNormalMatrix(modelview.data(), lighting->rescale_normal,
                                    normal_matrix);
  }
  const double white[4] = {1, 1, 1, 1};
  for (size_t i = 0; i < n; ++i) {
    double rgba[4] = {1, 1, 1, 1};
    if (lighting != nullptr) {
      double eye[3], normal[3];
      EyePositionAndNormal(modelview, normal_matrix, mesh, i, eye, normal);
      analysis::LightVertexReference(*lighting, eye, normal, white, rgba);
    }
    const analysis::WindowVertex& w = reference[i];
    pictures->reference.push_back({w.x, w.y, w.z, {rgba[0], rgba[1], rgba[2]}});
    pictures->chip.push_back(analysis::RasterVertex{});
    pictures->drawable.push_back(w.inside && !aligned[i].clipped ? 1 : 0);
  }
  for (size_t k = 0; k < output_count; ++k) {
    const VPoutputvertex& v = output[k];
    if (v.vertex < n) {
      pictures->chip[base + v.vertex] = {v.x, v.y, v.z, {v.r, v.g, v.b}};
    }
  }
  for (const uint32_t i : mesh.indices) indices->push_back(uint32_t(base + i));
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
        flag != "--out" && flag != "--fidelity" && flag != "--model" &&
        flag != "--vtp-frame" && flag != "--picture-frame" &&
        flag != "--image-error" && flag != "--image-error-pictures") {
      return Status::Error("vpsim run: " + flag + " with a scene (" +
                           options.scene +
                           " sets it; only --chip, --mode, --frames, --out, "
                           "--fidelity, --model, --vtp-frame, --picture-frame, "
                           "--image-error, --image-error-pictures and --quiet "
                           "apply)");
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
  for (const auto& [flag, frame] :
       {std::pair<const char*, int>{"--vtp-frame", options.vtp_frame},
        {"--picture-frame", options.picture_frame},
        {"--image-error-pictures", options.image_error_picture_frame}}) {
    if (frame >= frames) {
      return Status::Error(std::string("vpsim run: ") + flag + " " +
                           std::to_string(frame) + ": the scene runs frames 0.." +
                           std::to_string(frames - 1));
    }
  }
  const int vertex_frame = options.picture_frame >= 0 ? options.picture_frame
                                                      : options.vtp_frame;

  ChipConfig config;
  if (Status s = ResolveChipConfig(scene.chip, ConfigsDir(), &config);
      !s.ok()) {
    return Status::Error(scene.path + ": chip: " + s.message());
  }
  // The fitted level (tools/fitted_context.h) runs on the approximate
  // model's context, which it then replaces.
  const bool fitted = options.fidelity == "fitted";
  Fidelity fidelity = Fidelity::kApproximate;
  if (!fitted) {
    if (Status s = ParseFidelity(options.fidelity, &fidelity); !s.ok()) {
      return Status::Error("vpsim run: --" + s.message());
    }
  }
  const char* fidelity_name = fitted ? "fitted" : ToString(fidelity);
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
  if (fitted) {
    if (Status s = UseFittedLevel(guard.context, options.model); !s.ok()) {
      return Status::Error("vpsim run: --model: " + s.message());
    }
  }

  result->mesh = scene.path;
  result->vertices = geometry.drawn_vertices;
  result->triangles = geometry.drawn_triangles;
  result->frames.clear();
  result->vertex_frame = -1;
  result->vertex_data = viz::FrameVertexData();
  result->viz_files.clear();
  result->picture_message.clear();

  // A scene with lights is lit (§6); one without is transform-only, with
  // exactly the calls it made before lighting existed (the golden trace).
  const bool lit = !scene.lights.empty();

  // Static geometry: every mesh uploaded once, drawn once per instance.
  std::vector<VPuint> buffers(2 * geometry.meshes.size());
  vpGenBuffers(VPsizei(buffers.size()), buffers.data());
  for (size_t m = 0; m < geometry.meshes.size(); ++m) {
    const Mesh& mesh = geometry.meshes[m];
    vpBindBuffer(VP_ARRAY_BUFFER, buffers[2 * m]);
    if (lit) {
      // Positions then normals in the one static buffer.
      std::vector<float> both(mesh.positions);
      both.insert(both.end(), mesh.normals.begin(), mesh.normals.end());
      vpBufferData(VP_ARRAY_BUFFER, VPsizeiptr(both.size() * sizeof(float)),
                   both.data(), VP_STATIC_DRAW);
    } else {
      vpBufferData(VP_ARRAY_BUFFER,
                   VPsizeiptr(mesh.positions.size() * sizeof(float)),
                   mesh.positions.data(), VP_STATIC_DRAW);
    }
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
  // Lighting: what does not depend on the camera is set once; positions and
  // spot directions per frame (below). `lighting` is the reference's copy,
  // holding exactly the floats the API gets.
  LightingState lighting;
  int colour_bits = 8;
  if (lit) {
    vpEnableClientState(VP_NORMAL_ARRAY);
    vpEnable(VP_LIGHTING);
    // Object transforms may scale (fit, scale): GL's normal matrix then
    // changes normal lengths, so they are renormalised.
    vpEnable(VP_NORMALIZE);
    lighting.lighting = true;
    lighting.normalize = true;
    for (size_t i = 0; i < scene.lights.size(); ++i) {
      const SceneLight& from = scene.lights[i];
      LightSourceState& l = lighting.lights[i];
      const VPenum light = VP_LIGHT0 + VPenum(i);
      l.enabled = true;
      l.ambient = AsSent(from.ambient);
      l.diffuse = AsSent(from.diffuse);
      l.specular = AsSent(from.specular);
      l.constant_attenuation = double(float(from.constant_attenuation));
      l.linear_attenuation = double(float(from.linear_attenuation));
      l.quadratic_attenuation = double(float(from.quadratic_attenuation));
      l.spot_exponent = double(float(from.spot_exponent));
      l.spot_cutoff = double(float(from.spot_cutoff_degrees));
      const auto send = [&](VPenum pname, const std::array<double, 4>& v) {
        const float f[4] = {float(v[0]), float(v[1]), float(v[2]),
                            float(v[3])};
        vpLightfv(light, pname, f);
      };
      send(VP_AMBIENT, from.ambient);
      send(VP_DIFFUSE, from.diffuse);
      send(VP_SPECULAR, from.specular);
      vpLightf(light, VP_CONSTANT_ATTENUATION,
               float(from.constant_attenuation));
      vpLightf(light, VP_LINEAR_ATTENUATION, float(from.linear_attenuation));
      vpLightf(light, VP_QUADRATIC_ATTENUATION,
               float(from.quadratic_attenuation));
      vpLightf(light, VP_SPOT_EXPONENT, float(from.spot_exponent));
      vpLightf(light, VP_SPOT_CUTOFF, float(from.spot_cutoff_degrees));
      vpEnable(light);
    }
    VPint bits = 0;
    vpGetIntegerv(VP_COLOR_BITS, &bits);
    colour_bits = bits;
  }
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
           "violations,object_rms,object_max,max_depth_error";
    csv << (lit ? ",max_colour_lsb,colour_violations" : "");
    csv << (options.image_error ? ",image_rms\n" : "\n");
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
        fidelity_name);
    std::printf("%5s %10s %10s %6s %6s %6s %10s %10s %7s %9s %6s", "frame",
                "bytes_f32", "bytes_fix", "ratio", "lanes", "bits",
                "cycles_f32", "cycles_fix", "speedup", "max_px", "viol");
    if (lit) std::printf(" %8s %8s", "col_lsb", "col_viol");
    std::printf("\n");
  }

  std::unique_ptr<analysis::ImageErrorMeter> meter;
  if (options.image_error) {
    meter = std::make_unique<analysis::ImageErrorMeter>(scene.width,
                                                        scene.height);
    if (!meter->available()) {
      std::fprintf(stderr, "vpsim run: image-space error unavailable: %s\n",
                   meter->unavailable_reason().c_str());
    }
  }
  std::vector<analysis::WindowVertex> ref_out;
  std::vector<VPoutputvertex> chip_out;
  std::vector<analysis::ChipVertex> aligned;
  analysis::ErrorAccumulator errors;
  for (int frame = 0; frame < frames; ++frame) {
    const Matrix view = ViewMatrix(ScenePose(scene, geometry, frame));
    vpMatrixMode(VP_PROJECTION);
    vpLoadIdentity();
    vpFrustum(-right, right, -top, top, near_plane, far_plane);
    vpMatrixMode(VP_MODELVIEW);
    if (lit) {
      // With the view loaded, as GL transforms a light by the modelview of
      // its vpLight call: the scene's world coordinates become eye
      // coordinates, and the lights stay put while the camera moves.
      vpLoadMatrixd(view.data());
      for (size_t i = 0; i < scene.lights.size(); ++i) {
        const SceneLight& from = scene.lights[i];
        LightSourceState& l = lighting.lights[i];
        const VPenum light = VP_LIGHT0 + VPenum(i);
        const float p[4] = {float(from.position[0]), float(from.position[1]),
                            float(from.position[2]), float(from.position[3])};
        const float d[3] = {float(from.spot_direction[0]),
                            float(from.spot_direction[1]),
                            float(from.spot_direction[2])};
        vpLightfv(light, VP_POSITION, p);
        for (int r = 0; r < 4; ++r) {
          l.position[size_t(r)] = view[size_t(r)] * p[0] +
                                  view[size_t(4 + r)] * p[1] +
                                  view[size_t(8 + r)] * p[2] +
                                  view[size_t(12 + r)] * p[3];
        }
        // Only a spot uses its direction (cutoff 180 skips the test).
        if (from.type != SceneLight::Type::kSpot) continue;
        vpLightfv(light, VP_SPOT_DIRECTION, d);
        for (int r = 0; r < 3; ++r) {
          l.spot_direction[size_t(r)] = view[size_t(r)] * d[0] +
                                        view[size_t(4 + r)] * d[1] +
                                        view[size_t(8 + r)] * d[2];
        }
      }
    }
    reference.MatrixMode(analysis::MatrixStack::kProjection);
    reference.LoadIdentity();
    reference.Frustum(-right, right, -top, top, near_plane, far_plane);
    reference.MatrixMode(analysis::MatrixStack::kModelview);

    const bool is_vertex_frame = frame == vertex_frame;
    SetVertexPlanRecording(is_vertex_frame);
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = ThreadCpuSeconds();
    uint32_t bound = UINT32_MAX;
    int material = -2;  // none sent yet this frame (-1 is GL's default)
    for (const SceneDraw& draw : geometry.draws) {
      const Matrix modelview = ComposeMatrices(view, draw.model);
      vpLoadMatrixd(modelview.data());
      if (draw.mesh != bound) {
        bound = draw.mesh;
        vpBindBuffer(VP_ARRAY_BUFFER, buffers[2 * bound]);
        vpVertexPointer(3, VP_FLOAT, 0, nullptr);
        if (lit) {
          const size_t offset =
              geometry.meshes[bound].positions.size() * sizeof(float);
          vpNormalPointer(VP_FLOAT, 0, reinterpret_cast<const void*>(offset));
        }
        vpBindBuffer(VP_ELEMENT_ARRAY_BUFFER, buffers[2 * bound + 1]);
      }
      if (lit && draw.material != material) {
        // An object without a material gets GL's default one.
        material = draw.material;
        SendMaterial(material < 0 ? SceneMaterial{}
                                  : scene.materials[size_t(material)]);
      }
      vpDrawElements(VP_TRIANGLES,
                     VPsizei(geometry.meshes[draw.mesh].indices.size()),
                     VP_UNSIGNED_INT, nullptr);
    }
    vpSwapBuffers();
    const double simulator_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    const double cpu_seconds = ThreadCpuSeconds() - cpu_start;
    if (vpGetError() != VP_NO_ERROR) {
      return Status::Error("vpsim run: " + scene.path + ": frame " +
                           std::to_string(frame) + ": " + vpGetErrorMessage());
    }

    FrameResult fr;
    fr.frame = frame;
    fr.simulator_seconds = simulator_seconds;
    fr.simulator_cpu_seconds = cpu_seconds;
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
    // reference with its own modelview. The fitted level computes no
    // vertices: nothing to check.
    const VPuint n = fitted ? 0 : vpGetOutputVertexCount();
    chip_out.resize(n);
    if (n > 0) vpReadOutputVertices(0, n, chip_out.data());
    errors.Reset();
    size_t next = 0;
    // The image-space error's two pictures of the whole frame (§8): every
    // draw's vertices, chip's and reference's, one after another.
    analysis::FrameVertices pictures;
    std::vector<uint32_t> picture_indices;
    // The vertex frame (--vtp-frame, --picture-frame): every draw's mesh in
    // world coordinates, one after another, with its per-vertex data.
    const std::vector<DrawVertexPlan>* plans =
        is_vertex_frame ? LastFrameVertexPlans() : nullptr;
    std::vector<float> world_positions;
    std::vector<uint32_t> world_indices;
    viz::FrameVertexData frame_data;
    for (size_t d = 0; !fitted && d < geometry.draws.size(); ++d) {
      const SceneDraw& draw = geometry.draws[d];
      const Mesh& mesh = geometry.meshes[draw.mesh];
      const Matrix modelview = ComposeMatrices(view, draw.model);
      reference.LoadMatrix(modelview.data());
      reference.Transform(mesh.positions.data(), mesh.vertex_count(), &ref_out);
      // Vertices the draw did not send stay flagged clipped.
      aligned.assign(mesh.vertex_count(),
                     analysis::ChipVertex{0, 0, 0, 0, true});
      const size_t first = next;
      for (; next < chip_out.size() && chip_out[next].draw == d; ++next) {
        const VPoutputvertex& v = chip_out[next];
        if (v.vertex < aligned.size()) {
          aligned[v.vertex] = {v.x, v.y, v.z, v.w, v.clipped != 0};
        }
      }
      errors.Add(ref_out, aligned.data(), aligned.size(), scene.width,
                 scene.height, 0.0, 1.0, scene.tolerance_px);
      if (is_vertex_frame) {
        if (Status vs = AppendDrawVertexData(
                mesh, draw.model, ref_out, chip_out.data() + first,
                next - first,
                plans != nullptr && plans->size() == geometry.draws.size()
                    ? &(*plans)[d]
                    : nullptr,
                &world_positions, &world_indices, &frame_data);
            !vs.ok()) {
          return Status::Error("vpsim run: " + scene.path + ": frame " +
                               std::to_string(frame) + ", draw " +
                               std::to_string(d) + ": " + vs.message());
        }
      }
      if (lit) {
        lighting.front = ReferenceMaterial(
            draw.material < 0 ? SceneMaterial{}
                              : scene.materials[size_t(draw.material)]);
        CheckColours(lighting, modelview, mesh, chip_out.data() + first,
                     next - first, colour_bits, &fr);
      }
      if (meter) {
        AppendDrawPictures(lit ? &lighting : nullptr, modelview, mesh, ref_out,
                           aligned, chip_out.data() + first, next - first,
                           &pictures, &picture_indices);
      }
    }
    fr.error = errors.Result();
    if (meter) {
      fr.image_error = meter->Measure(pictures, picture_indices);
      if (write && frame == options.image_error_picture_frame &&
          meter->available()) {
        if (Status is = WriteImageErrorPictures(*meter, options.out_dir, frame,
                                                scene.width, scene.height);
            !is.ok()) {
          return is;
        }
      }
    }
    if (is_vertex_frame) {
      // The picture sees the world through the frame's view and projection.
      viz::FrameCamera camera;
      std::copy(view.begin(), view.end(), camera.modelview);
      vpGetDoublev(VP_PROJECTION_MATRIX, camera.projection);
      camera.width = scene.width;
      camera.height = scene.height;
      if (write) {
        const viz::MeshView world{world_positions.data(),
                                  world_positions.size() / 3,
                                  world_indices.data(), world_indices.size()};
        char title[256];
        std::snprintf(title, sizeof title,
                      "%s frame %d, %s, %dx%d, tolerance %g px",
                      scene.name.empty() ? "scene" : scene.name.c_str(), frame,
                      scene.mode.c_str(), scene.width, scene.height,
                      scene.tolerance_px);
        if (Status vs = WriteVertexFrameFiles(
                world, frame_data, camera, options.out_dir, frame,
                frame == options.picture_frame, title, options.quiet, result);
            !vs.ok()) {
          return vs;
        }
      }
      result->vertex_frame = frame;
      result->vertex_data = std::move(frame_data);
      result->vertex_camera = camera;
    }
    const VPframestats& s = fr.stats;
    if (!options.quiet) {
      std::printf(
          "%5d %10llu %10llu %6.3f %6.3f %6.2f %10llu %10llu %7.3f %9.4f "
          "%6llu",
          frame, (unsigned long long)s.float32_bus_bytes,
          (unsigned long long)s.bus_bytes, s.bus_bytes_ratio, s.lane_occupancy,
          s.bits_per_coordinate, (unsigned long long)s.float32_frame_cycles,
          (unsigned long long)s.frame_cycles, s.speedup, fr.error.max_px,
          (unsigned long long)fr.error.over_tolerance);
      if (lit) {
        std::printf(" %8.3f %8llu", fr.max_colour_lsb,
                    (unsigned long long)fr.colour_violations);
      }
      std::printf("\n");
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
          << fr.error.object_max << ',' << fr.error.max_depth_error;
      if (lit) csv << ',' << fr.max_colour_lsb << ',' << fr.colour_violations;
      // Empty when unavailable: never a number that was not measured.
      if (options.image_error) {
        csv << ',';
        if (fr.image_error.available) csv << fr.image_error.rms;
      }
      csv << '\n';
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
    json.Field("lights", uint64_t(scene.lights.size()));
    if (lit) json.Field("colour_bits", uint64_t(colour_bits));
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
      json.Field("simulator_cpu_seconds", fr.simulator_cpu_seconds);
      if (lit) {
        json.Field("max_colour_lsb", fr.max_colour_lsb);
        json.Field("colour_violations", fr.colour_violations);
      }
      if (fidelity == Fidelity::kCycle) {
        json.Field("approximate_frame_cycles", fr.approximate_frame_cycles);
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
  if (!options.quiet) {
    double seconds = 0, cycles = 0;
    for (const FrameResult& f : result->frames) {
      seconds += f.simulator_seconds;
      cycles += double(f.stats.frame_cycles);
    }
    const double count = double(std::max<size_t>(result->frames.size(), 1));
    if (fitted) {
      std::printf("%zu frames; screen and colour errors not measured: the "
                  "fitted level computes no vertices\n",
                  result->frames.size());
    } else {
      std::printf("%zu frames, %llu violations, max error %.4f px\n",
                  result->frames.size(),
                  (unsigned long long)result->total_violations(),
                  result->max_error_px());
    }
    if (lit && !fitted) {
      double worst = 0;
      uint64_t over = 0;
      for (const FrameResult& f : result->frames) {
        worst = std::max(worst, f.max_colour_lsb);
        over += f.colour_violations;
      }
      std::printf("lit by %zu lights, %d colour bits: %llu colour violations "
                  "(over 1 LSB), max colour error %.3f LSB\n",
                  scene.lights.size(), colour_bits, (unsigned long long)over,
                  worst);
    }
    if (meter) PrintImageErrorSummary(*meter, result->frames);
    std::printf(
        "fidelity %s: mean frame cycles %.0f, simulator %.3f ms per frame "
        "(draws to swap, arithmetic included)\n",
        fidelity_name, cycles / count, 1e3 * seconds / count);
  }
  return Status::Ok();
}

}  // namespace vpsim
