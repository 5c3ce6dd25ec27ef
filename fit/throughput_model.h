// Throughput model of a frame's cycles (issue 7, "Throughput models"),
// fitted with Ceres to measured runs: a roofline-like smooth maximum of the
// bus and compute terms plus what does not overlap with them,
//
//   cycles = || bus, || fetch, transform, vertex, lighting ||_p ||_q
//            + index + draw
//     bus       = a_bus * bus_cycles + b_burst * packet_burst_cycles
//                 + c_packet * packet_overhead_cycles
//     fetch     = a_fetch * fetch_cycles
//     transform = c_transform * transform_issues
//     vertex    = c_vertex * vertex_issues
//     lighting  = c_lit * lit_vertex_issues + c_wide * wide_light_issues
//                 + c_narrow * narrow_light_issues
//     index     = a_index * index_bus_cycles
//     draw      = c_draw * draws
//
// over the features of frame_features.h, with ||t||_p = (sum t_k^p)^(1/p)
// a smooth maximum whose sharpnesses p and q (>= 1) are fitted with the rest:
// the compute stages pass vertices through FIFOs of fifo_depth_vertices, the
// bus fills an input buffer of InputBufferBytes (384 bytes on the shipped
// chips, less than a batch's positions, let alone its normals), so the bus
// overlaps the compute stages less well than they overlap each other (fitted
// q is about 6, p about 16: on pci-bus-starved a lit frame whose bus and
// lighting times are within 25% takes 10-20% longer than either). Ceres
// needs derivatives, and a frame's batches are not all bound by the same
// stage, which a hard maximum of the frame's totals cannot express. The
// stages are pipelined (the chip overlaps them), hence the maximum; index
// packets and a draw's pipeline fill are timed on their own, hence the sums.
//
// Parameters are per-unit costs: cycles per ideal bus cycle, bursts lost to
// rounding per packet, cycles per nominal packet overhead cycle (arbitration),
// cycles per SIMD issue, cycles per draw. Those the chip's configuration
// gives (every multiplier of a feature in the chip's own units, nominally 1;
// half a burst lost per packet) are held to their nominal value by a weak
// prior (FitOptions::prior_weight) where the frames do not decide them. The fit
// minimises squared relative errors (pred - y) / y, the quantity MAPE averages.
// Standard errors come from ceres::Covariance over the Jacobian of those
// residuals at the optimum (J^T J)^-1, scaled by the residual variance s^2 =
// sum r^2 / (n - k): they assume the model is right and the relative errors are
// independent with one variance; where the model is wrong (a regime it lacks)
// they understate the real uncertainty.
//
// Where the model stops being accurate: what the features omit
// (frame_features.h), and frames whose batches alternate between stages in
// ways the cycle model overlaps only as far as its FIFOs allow; one q does
// not fit every such tie (lit frames on pci-bus-starved, where bus and
// lighting tie, are still under-predicted by 5-15% when that chip is held
// out).
#ifndef VPSIM_FIT_THROUGHPUT_MODEL_H_
#define VPSIM_FIT_THROUGHPUT_MODEL_H_

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/status.h"
#include "fit/frame_features.h"
#include "fit/results_table.h"

namespace vpsim::fit {

enum Parameter : int {
  kBusCyclesPerIdealCycle,
  kBurstsPerPacket,
  kPacketOverheadPerNominal,
  kFetchCyclesPerIdealCycle,
  kCyclesPerTransformIssue,
  kCyclesPerVertexIssue,
  kCyclesPerLitVertexIssue,
  kCyclesPerWideLightIssue,
  kCyclesPerNarrowLightIssue,
  kIndexCyclesPerIdealCycle,
  kCyclesPerDraw,
  kSharpness,
  kBusSharpness,
  kParameterCount
};

struct ParameterInfo {
  const char* name;  // snake_case, as in fit.json
  const char* unit;
  const char* description;
  double initial;  // the fit's starting point (the chip's nominal cost)
  double lower;    // bound the fit keeps to
  // The chip's configuration gives this cost (a multiplier of a feature in
  // the chip's own units, nominally `initial`): the fit holds it to that
  // nominal value by a weak prior (FitOptions::prior_weight), which decides
  // only what the frames leave undecided.
  bool nominal_prior;
};
const ParameterInfo& DescribeParameter(int parameter);

struct ThroughputModel {
  std::array<double, kParameterCount> values{};
  // From the covariance (see the file comment); 0 where it was not computed,
  // NaN where the parameter is not identifiable from the data (the
  // covariance is rank-deficient in its direction).
  std::array<double, kParameterCount> standard_errors{};
  // The initial values of DescribeParameter.
  static ThroughputModel Initial();
  double PredictCycles(const FrameFeatures& features) const;
};

// Leave-one-out over the values of a column: each value's rows are held out
// in turn, the model fitted on the others predicts them. Named splits:
// "leave-one-mesh-out" (column workload), "leave-one-chip-out" (column chip),
// or "leave-one-out:COLUMN" for any text column.
struct FoldResult {
  std::string held_out;  // the column value held out
  size_t train_rows = 0, test_rows = 0;
  double mape_percent = 0;  // over the held-out rows
  double max_ape_percent = 0;
};
struct SplitResult {
  std::string name;    // e.g. "leave-one-mesh-out"
  std::string column;  // e.g. "workload"
  std::vector<FoldResult> folds;
  double mape_percent = 0;  // over every held-out row of every fold
  double max_ape_percent = 0;
  // Per row of the table, the held-out prediction of the fold that held it
  // out (cycles): which frames miss.
  std::vector<double> predictions;
  // Empty when it ran; else why not (the column has one value: nothing to
  // hold out), and folds is empty.
  std::string not_run;
};

struct FitOptions {
  // Where the chip column's names resolve (ResolveChipConfig).
  std::string configs_dir;
  // The measured figure to fit.
  std::string target = "timing.frame_cycles";
  std::vector<std::string> splits = {"leave-one-mesh-out",
                                     "leave-one-chip-out"};
  // Huber loss on the relative residuals, scale huber_scale (0.05 = 5%):
  // frames of a regime the model lacks weigh linearly, not quadratically.
  bool robust_loss = false;
  double huber_scale = 0.05;
  // Weight w of the prior that holds each cost the chip's configuration
  // gives (ParameterInfo::nominal_prior) to its nominal value a0: one extra
  // residual w * (a - a0) / a0 per such parameter beside the frames' relative
  // residuals, i.e. a cost twice its nominal counts as much as one frame
  // missed by w. It decides directions the frames do not: on chips that
  // share a bus and an unpacker the bus, unpack and per-packet terms are
  // (nearly) proportional, so without it a fit that holds a chip out trades
  // them freely and extrapolates wrongly to a chip whose bus differs
  // (leave-one-chip-out, pci-bus-starved). A parameter the frames do decide
  // moves by far less than its standard error: the prior's curvature, w^2 /
  // a0^2, is small against the frames' (hundreds of residuals each of
  // sensitivity ~1 / a0). 0 turns the prior off.
  double prior_weight = 0.05;
  int max_iterations = 200;
};

struct FitResult {
  ThroughputModel model;  // fitted on every row
  size_t rows = 0;
  double mape_percent = 0;  // on the rows it was fitted on
  double max_ape_percent = 0;
  double residual_sigma = 0;  // s: rms relative residual, n - k dof
  double prior_weight = 0;    // FitOptions::prior_weight of the fit
  bool covariance_ok = false;
  std::string covariance_note;  // why not, or "rank k of K"
  std::string solver_report;    // ceres::Solver::Summary::BriefReport()
  std::vector<SplitResult> splits;
  // Parameters with errors, the MAPE per split: a few lines.
  std::string Summary() const;
};

// Fits features -> cycles (same length, cycles > 0). Fills model, rows,
// mape, sigma, covariance and solver report; no splits.
Status FitFeatures(const std::vector<FrameFeatures>& features,
                   const std::vector<double>& cycles, const FitOptions& options,
                   FitResult* result);

// A results table's features and targets: the chip column's configs are
// loaded by name from options.configs_dir (once per name). Errors name the
// file, line and column.
Status TableFeatures(const ResultsTable& table, const FitOptions& options,
                     std::vector<FrameFeatures>* features,
                     std::vector<double>* cycles);

// Fits every row, then each named split's folds. An unknown split name or a
// missing split column is an error naming it; a split column with one value
// (nothing to hold out) gives a SplitResult with not_run set.
Status FitThroughputModel(const ResultsTable& table, const FitOptions& options,
                          FitResult* result);

// The model's mean and largest absolute percentage error on rows.
void PercentageErrors(const ThroughputModel& model,
                      const std::vector<FrameFeatures>& features,
                      const std::vector<double>& cycles, double* mape_percent,
                      double* max_ape_percent);

}  // namespace vpsim::fit

#endif  // VPSIM_FIT_THROUGHPUT_MODEL_H_
