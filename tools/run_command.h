// `vpsim run`: an orbiting camera around a mesh, drawn through the driver API
// on the simulated chip and, with the same calls, through the double-precision
// reference; per frame it prints and writes (CSV, JSON) bus bytes, lanes,
// cycles against the float32 baseline, and the screen error.
#ifndef VPSIM_TOOLS_RUN_COMMAND_H_
#define VPSIM_TOOLS_RUN_COMMAND_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "analysis/error_metrics.h"
#include "analysis/image_error.h"
#include "core/status.h"
#include "viz/frame_data.h"
#include "vpsim/vp.h"

namespace vpsim {

struct RunOptions {
  std::string mesh;          // empty: the bundled default mesh
  int frames = 36;
  int width = 1024;
  int height = 1024;
  double tolerance_px = 1.0;
  std::string chip = "geforce2";  // shipped name or a .cfg path
  std::string mode = "uniform";   // uniform | view-dependent | float32
  int bits = 0;                   // > 0: client-set bits (uniform mode)
  double fov_degrees = 60.0;
  double far_over_near = 100.0;
  double distance_scale = 1.0;    // 1: the mesh's bounding sphere fills the view
  std::string out_dir = "vpsim-out";  // empty: write nothing
  int dump_frame = -1;            // >= 0: write that frame's vertices as CSV
  bool quiet = false;
  bool spatial = false;           // §5.1, with mode view-dependent
  bool temporal = false;          // §5.2, with mode view-dependent
  // approximate (per-batch analytic, the default) or cycle (cycle-stepped
  // reference). In cycle mode the frame's cycle statistics are the cycle
  // model's and each frame also reports the approximate model's cycles.
  // ... or fitted: the driver plans and encodes, the chip is not run, and
  // the frame's cycles come from the throughput model in `model` (a fit.json
  // of vpsim fit; fit/fitted_level.h); no output vertices, no screen error.
  std::string fidelity = "approximate";
  std::string model;
  // A scene file (YAML or JSON, workloads/scene.h), given as the positional
  // argument: it sets the workload; see RunScene (tools/scene_run.h).
  std::string scene;
  std::vector<std::string> flags_given;  // as typed, e.g. "--chip"
  // Only cycles and bytes: the chip skips divide, viewport and output
  // storage (vpHint(VP_OUTPUT_HINT, VP_TIMING_ONLY)) and the run skips the
  // reference comparison; the statistics are the same bit for bit.
  bool timing_only = false;
  // Node culling of view-dependent draws: none | frustum | backface | all
  // (backface also enables VP_CULL_FACE, culling back faces, CCW front).
  std::string cull = "none";
  // Lighting (§6): lights fixed to the camera, 0 = lighting off.
  int lights = 0;                       // 0..8
  std::string light_type = "directional";  // directional | point | spot
  double shininess = 32;                // material shininess, 0..128
  double specular = 0.5;                // material specular grey, 0..1
  int colour_bits = 8;                  // VP_COLOR_BITS, 1..16
  bool cull_even_if_costlier = false;  // VP_NODE_CULL_EVEN_IF_COSTLIER
  // Image-space error (paper §8, analysis/image_error.h) per frame: the
  // chip's output and the reference rasterised by OSMesa at width x height.
  // Costs two rasterisations per frame; not with timing_only or a scene.
  bool image_error = false;
  // With image_error and out_dir: frame K's two pictures and their
  // difference as BMP files (frame_K_chip.bmp, frame_K_reference.bmp,
  // frame_K_difference.bmp, the difference x8). -1: none.
  int image_error_picture_frame = -1;
  // Issue 7's VTK output (viz/), into out_dir. vtp_frame >= 0: that frame's
  // per-vertex data as DIR/frame_N.vtp (viz/frame_export.h); picture_frame
  // >= 0: that frame's .vtp and DIR/frame_N_bits.png (viz/bits_picture.h).
  // charts: DIR/bus_bytes.png, lane_occupancy.png, cycles.png at the end.
  // Without a display the pictures are skipped with a message (the .vtp and
  // the CSV/JSON are still written) and the run still succeeds.
  int vtp_frame = -1;
  int picture_frame = -1;
  bool charts = false;
};

struct FrameResult {
  int frame = 0;
  VPframestats stats{};
  // Every statistic of the frame (vpGetStat): "group.name" and value.
  std::vector<std::pair<std::string, double>> all_stats;
  analysis::ScreenError error;
  // --fidelity cycle: the approximate model's frame cycles of the same frame
  // (0 in approximate mode), and the host time the frame took to simulate.
  uint64_t approximate_frame_cycles = 0;
  double simulator_seconds = 0;
  // The same span in CPU seconds of the calling thread (core/cpu_clock.h):
  // what the simulator cost, whatever else the machine was doing.
  double simulator_cpu_seconds = 0;
  // Over the vertices the chip kept: the mean bits they were sent with, and
  // the mean representation-only limit (analysis/representation_limit.h) of
  // the vertices inside the view volume.
  double kept_bits = 0;
  double limit_bits = 0;
  // Lighting: the largest colour error against the double reference lit at
  // the client's positions, in LSB of the colour bits, and vertices over 1.
  double max_colour_lsb = 0;
  uint64_t colour_violations = 0;
  // With RunOptions::image_error: e_rms of the frame's picture (available
  // false, with the reason, when there is no OSMesa). Otherwise unset.
  analysis::ImageError image_error;
};

struct RunResult {
  std::string mesh;
  uint64_t vertices = 0;
  uint64_t triangles = 0;
  std::vector<FrameResult> frames;
  // With vtp_frame or picture_frame (the picture's frame if both): that
  // frame's per-client-vertex data and camera, also when out_dir is "";
  // vertex_frame is -1 otherwise.
  int vertex_frame = -1;
  viz::FrameVertexData vertex_data;
  viz::FrameCamera vertex_camera;
  // Files the VTK output wrote (.vtp, PNGs), and, when pictures were asked
  // for and there is no display, the message saying so (else empty).
  std::vector<std::string> viz_files;
  std::string picture_message;
  double vtp_write_seconds = 0;
  uint64_t total_violations() const;
  double max_error_px() const;
};

// Parses `vpsim run` arguments (argv[0] is "run"). --help prints the usage to
// stdout and sets *help.
Status ParseRunOptions(int argc, const char* const* argv, RunOptions* options,
                       bool* help);
std::string RunUsage();

// The bundled data folder: $VPSIM_DATA_DIR, else the source tree's data/.
std::string DataDir();
std::string ConfigsDir();

Status Run(const RunOptions& options, RunResult* result);

}  // namespace vpsim

#endif  // VPSIM_TOOLS_RUN_COMMAND_H_
