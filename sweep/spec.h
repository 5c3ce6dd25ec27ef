// A sweep specification: the axes of a grid of `vpsim run`s (workloads x
// chips x precision settings) read from a YAML or JSON file (yaml-cpp), with
// the file:line: key errors of the scene reader (workloads/scene.h).
//
// Every axis takes one value or a list; a missing axis has the single default
// in brackets:
//   workloads       (required) mesh files, scene files (.yaml, .yml, .json)
//                   or `bundled` (the bundled bunny, data/meshes); relative
//                   paths are relative to the spec file's folder
//   chips           [geforce2] shipped names or .cfg files
//   modes           [uniform] uniform | view-dependent | float32
//   coherence       [none] none | spatial | temporal | spatial+temporal
//   cull            [none] none | frustum | backface | all
//   lights          [0] 0..8 (directional, fixed to the camera)
//   colour_bits     [8] 1..16
//   tolerances_px   [1] [1/65536, 1e6]
//   fidelity        [approximate] approximate | cycle
//   width, height   [1024] 1..16384
//   distance_scale  [1] [0.01, 1e6]
// and scalars:
//   frames          [36] 1..1000000; a scene runs its own path's frames
//                   unless frames is given (then its first N)
//   max_points      [4096] 1..1000000: a grid with more combinations than
//                   this is refused before anything runs
// An unknown key, a wrong type, a value out of range or a repeated value is
// an error naming the file, the line and the key, e.g.
//   sweeps/x.yaml:4: tolerances_px[1]: expected a number in [1.52588e-05,
//   1e+06], got 'fine'
#ifndef VPSIM_SWEEP_SPEC_H_
#define VPSIM_SWEEP_SPEC_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace vpsim::sweep {

struct Workload {
  std::string text;    // as written in the spec (the table's workload column)
  std::string path;    // resolved against the spec's folder; "" for bundled
  bool scene = false;  // a scene file: it sets its own lights, viewport, ...
  std::string label;   // short name for point keys: the file's stem
};

struct Chip {
  std::string text;          // as written
  std::string name_or_path;  // a shipped name, or the resolved .cfg path
};

struct Spec {
  std::string path;  // as given, for messages
  std::vector<Workload> workloads;
  std::vector<Chip> chips;
  std::vector<std::string> modes;
  std::vector<std::string> coherence;
  std::vector<std::string> cull;
  std::vector<int> lights;
  std::vector<int> colour_bits;
  std::vector<double> tolerances_px;
  std::vector<std::string> fidelity;
  std::vector<int> width;
  std::vector<int> height;
  std::vector<double> distance_scale;
  int frames = 36;
  bool frames_given = false;
  int64_t max_points = 4096;
};

constexpr int64_t kMaxPointsLimit = 1000000;

// Parses `text` (the file's contents; `path` for messages and for resolving
// relative paths). Checks that every mesh and .cfg exists and that every
// scene file parses; meshes are loaded only when their points run.
Status ParseSpec(const std::string& text, const std::string& path, Spec* spec);
Status ReadSpec(const std::string& path, Spec* spec);

// The spec in one canonical form: one line per axis ("modes: uniform;
// view-dependent"), values as written (workloads, chips) or in shortest
// round-trip form (numbers), defaults filled in. Two specs that run the same
// points have the same canonical text whatever their formatting, key order or
// file name. max_points is not part of it (it changes no result).
std::string CanonicalText(const Spec& spec);
// FNV-1a 64 of the canonical text, 16 hex digits.
std::string CanonicalHash(const std::string& canonical_text);
// What differs between two canonical texts, line by line: "modes: was
// 'uniform', now 'uniform; float32'"; "" when they are equal.
std::string DescribeDifference(const std::string& was, const std::string& now);

// Shortest round-trip decimal form of v (std::to_chars): the one number
// format of the sweep's tables and keys.
std::string FormatNumber(double v);

}  // namespace vpsim::sweep

#endif  // VPSIM_SWEEP_SPEC_H_
