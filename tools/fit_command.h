// `vpsim fit`: fits the throughput model of fit/throughput_model.h to a sweep
// results table (vpsim sweep's results.csv) or to measured data it generates
// itself (--generate: vpsim::Run over meshes x chips x settings, one row per
// frame in the same CSV shape), prints the parameters with their standard
// errors and the held-out MAPE per split, and writes fit.json (and, when it
// generated them, results.csv) into --out.
#ifndef VPSIM_TOOLS_FIT_COMMAND_H_
#define VPSIM_TOOLS_FIT_COMMAND_H_

#include <string>
#include <vector>

#include "core/status.h"
#include "fit/results_table.h"
#include "fit/throughput_model.h"

namespace vpsim {

// One setting of the generator's grid: `vpsim run` options besides mesh,
// chip and frames.
struct FitSetting {
  std::string mode = "uniform";  // uniform | view-dependent | float32
  double tolerance_px = 1.0;
  int lights = 0;
  int colour_bits = 8;
  std::string coherence = "none";  // none | spatial | temporal
  std::string cull = "none";
  double distance_scale = 1.0;
  int bits = 0;  // > 0: client-set bits per coordinate (mode uniform)
  std::string light_type = "directional";  // directional | point | spot
};
// The default grid: uniform at 1, 0.25 and 4 px, view-dependent (near and
// far, spatial, culled, temporal), float32, 1 and 3 lights at 8 colour bits
// and 2 lights at 5.
std::vector<FitSetting> DefaultFitSettings();
// The grid `vpsim report` fits on (few meshes, few frames): chosen so that
// every parameter is decided on each chip, not only on the one chip whose
// configuration sets it apart, so that holding a chip out still identifies
// it. On chips with lanes of 4, 8, 16 and 32 bits the default grid's unlit
// frames use only 16- and 32-bit lanes (uniform 1 and 4 px plan the same 15
// bits, view-dependent 9 to 12) and its lit frames put the wide and the
// narrow lighting terms on the same two lane widths, so only bit-sliced
// (any lane width) and wide-simd tell those terms apart. Here client-set 6
// and 3 bits reach the 8- and 4-bit lanes and make geforce2 and bit-sliced
// divide-bound (under 1% of the default grid's batches on those chips),
// 3 colour bits put the wide lighting operands on 16-bit lanes, and lit
// view-dependent and float32 frames vary the lit widths again; the default
// grid's duplicates (uniform 4 px, culled) are left out.
std::vector<FitSetting> ReportFitSettings();
// One setting in words, e.g. "uniform 6 bits", "view-dependent 1 px, far
// (distance x3)", "uniform 1 px, 2 lights at 3 colour bits".
std::string DescribeFitSetting(const FitSetting& setting);

struct FitDataOptions {
  std::vector<std::string> meshes;  // empty: the bundled bunny
  std::vector<std::string> chips = {"geforce2", "pci-bus-starved", "wide-simd",
                                    "bit-sliced"};
  std::vector<FitSetting> settings = DefaultFitSettings();
  int frames = 6;                  // of a full orbit each
  std::string fidelity = "cycle";  // the timing the table records
  bool progress = false;           // a line per run on stderr
};

// Runs every mesh x chip x setting through vpsim::Run (writing nothing) and
// fills *table: the axis columns (point, workload = the mesh file's stem,
// chip, mode, tolerance_px, colour_bits, coherence, lights, cull, fidelity,
// frame, distance_scale), then every statistic of FrameResult::all_stats,
// doubles in shortest round-trip text. Deterministic: the same options give
// the same table byte for byte.
Status GenerateFitTable(const FitDataOptions& options,
                        fit::ResultsTable* table);

struct FitCommandOptions {
  std::string results;    // a results CSV (positional), or
  bool generate = false;  // generate one
  FitDataOptions data;
  bool shared_meshes = false;  // --shared-meshes: the default shared set
  std::string out_dir = "vpsim-fit";
  fit::FitOptions fit;
  bool quiet = false;
  std::string command_line;
};
// The shared meshes the generator uses with --shared-meshes (those present).
std::vector<std::string> SharedFitMeshes(const std::string& shared_dir);

Status ParseFitOptions(int argc, const char* const* argv,
                       FitCommandOptions* options, bool* help);
std::string FitUsage();
Status FitCommand(const FitCommandOptions& options, fit::FitResult* result);

}  // namespace vpsim

#endif  // VPSIM_TOOLS_FIT_COMMAND_H_
