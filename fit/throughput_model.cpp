#include "fit/throughput_model.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <set>

#include "chip_model/chip_config.h"
#include "core/check.h"

namespace vpsim::fit {
namespace {

const ParameterInfo kParameters[kParameterCount] = {
    {"bus_cycles_per_ideal_cycle", "cycles/cycle",
     "bus cycles per ideal bus cycle (bytes / bus_bytes_per_cycle)", 1.0, 1e-6,
     true},
    {"bursts_per_packet", "bursts/packet",
     "bus bursts lost to rounding per packet (transfers are whole bursts)", 0.5,
     0.0, true},
    {"packet_overhead_per_nominal", "cycles/cycle",
     "bus cycles per nominal packet overhead cycle (transaction overhead + "
     "half a cycle of rounding), added to the bus term",
     1.0, 0.0, true},
    {"fetch_cycles_per_ideal_cycle", "cycles/cycle",
     "unpacker cycles per ideal unpack cycle (bits / unpack_bits_per_cycle)",
     1.0, 1e-6, true},
    {"cycles_per_transform_issue", "cycles/issue",
     "transform cycles per lane-packed SIMD multiply-accumulate issue", 1.0,
     1e-6, true},
    {"cycles_per_vertex_issue", "cycles/issue",
     "divide/output cycles per vertex issue (reciprocal + 3 MACs on 32-bit "
     "lanes, or output)",
     1.0, 1e-6, true},
    {"cycles_per_lit_vertex_issue", "cycles/issue",
     "lighting cycles per issue of a lit vertex's eye-space position and "
     "normal",
     1.0, 0.0, false},
    {"cycles_per_wide_light_issue", "cycles/issue",
     "lighting cycles per light evaluation per wide-lane issue (specular, spot "
     "powers)",
     4.0, 0.0, false},
    {"cycles_per_narrow_light_issue", "cycles/issue",
     "lighting cycles per light evaluation per narrow-lane issue (diffuse, "
     "ambient)",
     4.0, 0.0, false},
    {"index_cycles_per_ideal_cycle", "cycles/cycle",
     "cycles per ideal bus cycle of index packets (timed on their own)", 1.0,
     0.0, true},
    {"cycles_per_draw", "cycles/draw", "per-draw overhead: the pipeline's fill",
     60.0, 0.0, false},
    {"sharpness", "-",
     "p of the smooth maximum (sum t^p)^(1/p) over the pipelined compute "
     "terms",
     8.0, 1.0, false},
    {"bus_sharpness", "-",
     "q of the smooth maximum (bus^q + compute^q)^(1/q) of the bus term and "
     "the compute terms' maximum",
     8.0, 1.0, false},
};

// ||t||_p = (sum t_k^p)^(1/p), scaled by the largest term so that (t/m)^p
// stays in [0, 1] for any p; a zero term is left out (d/dp 0^p would be
// 0 * log 0).
template <typename T>
T SmoothMax(const T* terms, int n, const T& p) {
  using std::pow;
  T largest = T(0);
  for (int i = 0; i < n; ++i) {
    if (terms[i] > largest) largest = terms[i];
  }
  if (!(largest > T(0))) return T(0);
  T sum = T(0);
  for (int i = 0; i < n; ++i) {
    if (terms[i] > T(0)) sum += pow(terms[i] / largest, p);
  }
  return largest * pow(sum, T(1) / p);
}

template <typename T>
T Predict(const T* a, const FrameFeatures& f) {
  const T compute_terms[4] = {
      a[kFetchCyclesPerIdealCycle] * f.fetch_cycles,
      a[kCyclesPerTransformIssue] * f.transform_issues,
      a[kCyclesPerVertexIssue] * f.vertex_issues,
      a[kCyclesPerLitVertexIssue] * f.lit_vertex_issues +
          a[kCyclesPerWideLightIssue] * f.wide_light_issues +
          a[kCyclesPerNarrowLightIssue] * f.narrow_light_issues};
  const T outer[2] = {
      a[kBusCyclesPerIdealCycle] * f.bus_cycles +
          a[kBurstsPerPacket] * f.packet_burst_cycles +
          a[kPacketOverheadPerNominal] * f.packet_overhead_cycles,
      SmoothMax(compute_terms, 4, a[kSharpness])};
  return SmoothMax(outer, 2, a[kBusSharpness]) +
         a[kIndexCyclesPerIdealCycle] * f.index_bus_cycles +
         a[kCyclesPerDraw] * f.draws;
}

// Relative residual (pred - y) / y: the fit minimises what MAPE measures.
struct RelativeError {
  RelativeError(const FrameFeatures& features, double cycles)
      : features_(features), cycles_(cycles) {}
  template <typename T>
  bool operator()(const T* a, T* residual) const {
    residual[0] = (Predict(a, features_) - T(cycles_)) / T(cycles_);
    return true;
  }
  FrameFeatures features_;
  double cycles_;
};

// The prior of FitOptions::prior_weight on parameter k: w * (a_k - a0) / a0.
struct NominalPrior {
  NominalPrior(int parameter, double weight)
      : parameter_(parameter),
        weight_(weight),
        nominal_(kParameters[parameter].initial) {}
  template <typename T>
  bool operator()(const T* a, T* residual) const {
    residual[0] = T(weight_) * (a[parameter_] - T(nominal_)) / T(nominal_);
    return true;
  }
  int parameter_;
  double weight_, nominal_;
};

// Columns of the Jacobian this small against the largest (each scaled by
// its parameter's magnitude) are directions the data does not constrain.
constexpr double kUnidentifiable = 1e-7;

struct Solved {
  ThroughputModel model;
  double sigma = 0;
  bool covariance_ok = false;
  std::string covariance_note;
  std::string report;
};

Status Solve(const std::vector<FrameFeatures>& features,
             const std::vector<double>& cycles, const FitOptions& options,
             bool covariance, Solved* out) {
  if (features.size() != cycles.size()) {
    return Status::Error("fit: " + std::to_string(features.size()) +
                         " feature rows but " + std::to_string(cycles.size()) +
                         " targets");
  }
  if (features.size() < size_t(kParameterCount) + 1) {
    return Status::Error("fit: " + std::to_string(features.size()) +
                         " rows; at least " +
                         std::to_string(kParameterCount + 1) + " needed for " +
                         std::to_string(kParameterCount) + " parameters");
  }
  for (size_t i = 0; i < cycles.size(); ++i) {
    if (!(cycles[i] > 0) || !std::isfinite(cycles[i])) {
      return Status::Error("fit: row " + std::to_string(i) + ": target " +
                           std::to_string(cycles[i]) +
                           " is not a positive number of cycles");
    }
  }
  ThroughputModel model = ThroughputModel::Initial();
  double* a = model.values.data();
  ceres::Problem problem;
  for (size_t i = 0; i < features.size(); ++i) {
    auto* cost =
        new ceres::AutoDiffCostFunction<RelativeError, 1, kParameterCount>(
            new RelativeError(features[i], cycles[i]));
    ceres::LossFunction* loss = options.robust_loss
                                    ? new ceres::HuberLoss(options.huber_scale)
                                    : nullptr;
    problem.AddResidualBlock(cost, loss, a);
  }
  if (!(options.prior_weight >= 0) || !std::isfinite(options.prior_weight)) {
    return Status::Error("fit: prior weight " +
                         std::to_string(options.prior_weight) +
                         ": expected a finite number >= 0");
  }
  if (options.prior_weight > 0) {
    for (int k = 0; k < kParameterCount; ++k) {
      if (!kParameters[k].nominal_prior) continue;
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<NominalPrior, 1, kParameterCount>(
              new NominalPrior(k, options.prior_weight)),
          nullptr, a);
    }
  }
  for (int k = 0; k < kParameterCount; ++k) {
    problem.SetParameterLowerBound(a, k, kParameters[k].lower);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    return Status::Error("fit: Ceres found no usable solution: " +
                         summary.BriefReport());
  }
  out->report = summary.BriefReport();

  // Residual variance and the Jacobian's identifiable directions.
  ceres::Problem::EvaluateOptions eval;
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  double cost = 0;
  problem.Evaluate(eval, &cost, &residuals, nullptr,
                   covariance ? &jacobian : nullptr);
  double sum_sq = 0;
  for (size_t i = 0; i < features.size(); ++i) {
    const double r = (Predict(a, features[i]) - cycles[i]) / cycles[i];
    sum_sq += r * r;
  }
  out->model = model;
  out->model.standard_errors.fill(0.0);
  if (!covariance) {
    out->sigma = std::sqrt(sum_sq / double(features.size() - kParameterCount));
    return Status::Ok();
  }
  std::array<double, kParameterCount> column_norm{};
  // The frames' rows only (the prior's come after them): whether the data
  // constrains a parameter.
  const int data_rows = int(features.size());
  for (int row = 0; row < data_rows; ++row) {
    for (int j = jacobian.rows[size_t(row)]; j < jacobian.rows[size_t(row) + 1];
         ++j) {
      const double v = jacobian.values[size_t(j)];
      column_norm[size_t(jacobian.cols[size_t(j)])] += v * v;
    }
  }
  double largest = 0;
  std::array<double, kParameterCount> sensitivity{};
  for (int k = 0; k < kParameterCount; ++k) {
    sensitivity[size_t(k)] =
        std::sqrt(column_norm[size_t(k)]) * std::max(std::fabs(a[k]), 1e-3);
    largest = std::max(largest, sensitivity[size_t(k)]);
  }
  std::vector<int> fixed;
  std::string note;
  for (int k = 0; k < kParameterCount; ++k) {
    // A parameter held at its lower bound has no Gaussian error to speak of.
    const bool at_bound =
        a[k] <=
        kParameters[k].lower + 1e-9 * std::max(1e-3, kParameters[k].lower);
    if (sensitivity[size_t(k)] <= kUnidentifiable * largest || at_bound) {
      fixed.push_back(k);
      note += std::string(note.empty() ? "" : ", ") + kParameters[k].name +
              (at_bound ? " (at its bound)"
               : kParameters[k].nominal_prior && options.prior_weight > 0
                   ? " (not constrained by the data: its nominal value, by "
                     "the prior)"
                   : " (not constrained by the data)");
    }
  }
  const int free = kParameterCount - int(fixed.size());
  out->sigma = std::sqrt(
      sum_sq / double(std::max<size_t>(1, features.size() - size_t(free))));
  if (free == 0) {
    out->covariance_note = "no free parameter: " + note;
    out->model.standard_errors.fill(std::numeric_limits<double>::quiet_NaN());
    return Status::Ok();
  }
  if (!fixed.empty()) {
    problem.SetManifold(a, new ceres::SubsetManifold(kParameterCount, fixed));
  }
  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;
  cov_options.apply_loss_function = true;
  ceres::Covariance cov(cov_options);
  const std::vector<std::pair<const double*, const double*>> blocks = {{a, a}};
  if (!cov.Compute(blocks, &problem)) {
    out->covariance_ok = false;
    out->covariance_note =
        "ceres::Covariance failed (Jacobian rank-deficient beyond the "
        "parameters held fixed" +
        (note.empty() ? std::string(")") : "; held fixed: " + note + ")");
    out->model.standard_errors.fill(std::numeric_limits<double>::quiet_NaN());
    return Status::Ok();
  }
  std::array<double, kParameterCount * kParameterCount> c{};
  cov.GetCovarianceBlock(a, a, c.data());
  // Ceres assumes unit-variance residuals: scale by s^2.
  const double s2 = out->sigma * out->sigma;
  for (int k = 0; k < kParameterCount; ++k) {
    out->model.standard_errors[size_t(k)] =
        std::sqrt(std::max(0.0, c[size_t(k * kParameterCount + k)]) * s2);
  }
  for (int k : fixed) {
    out->model.standard_errors[size_t(k)] =
        std::numeric_limits<double>::quiet_NaN();
  }
  out->covariance_ok = true;
  out->covariance_note = std::to_string(free) + " of " +
                         std::to_string(kParameterCount) + " parameters free" +
                         (note.empty() ? "" : "; held fixed: " + note);
  return Status::Ok();
}

struct SplitSpec {
  std::string name;
  std::string column;
};

Status ParseSplit(const std::string& name, SplitSpec* spec) {
  if (name == "leave-one-mesh-out") {
    *spec = {name, "workload"};
  } else if (name == "leave-one-chip-out") {
    *spec = {name, "chip"};
  } else if (name.starts_with("leave-one-out:") && name.size() > 14) {
    *spec = {name, name.substr(14)};
  } else {
    return Status::Error("fit: split " + name +
                         ": expected leave-one-mesh-out, leave-one-chip-out or "
                         "leave-one-out:COLUMN");
  }
  return Status::Ok();
}

}  // namespace

const ParameterInfo& DescribeParameter(int parameter) {
  VPSIM_CHECK(parameter >= 0 && parameter < kParameterCount);
  return kParameters[parameter];
}

ThroughputModel ThroughputModel::Initial() {
  ThroughputModel m;
  for (int k = 0; k < kParameterCount; ++k)
    m.values[size_t(k)] = kParameters[k].initial;
  return m;
}

double ThroughputModel::PredictCycles(const FrameFeatures& features) const {
  return Predict(values.data(), features);
}

void PercentageErrors(const ThroughputModel& model,
                      const std::vector<FrameFeatures>& features,
                      const std::vector<double>& cycles, double* mape_percent,
                      double* max_ape_percent) {
  double sum = 0, worst = 0;
  for (size_t i = 0; i < features.size(); ++i) {
    const double ape = 100.0 *
                       std::fabs(model.PredictCycles(features[i]) - cycles[i]) /
                       cycles[i];
    sum += ape;
    worst = std::max(worst, ape);
  }
  *mape_percent = features.empty() ? 0.0 : sum / double(features.size());
  *max_ape_percent = worst;
}

Status FitFeatures(const std::vector<FrameFeatures>& features,
                   const std::vector<double>& cycles, const FitOptions& options,
                   FitResult* result) {
  Solved solved;
  if (Status s = Solve(features, cycles, options, true, &solved); !s.ok())
    return s;
  result->model = solved.model;
  result->rows = features.size();
  result->residual_sigma = solved.sigma;
  result->prior_weight = options.prior_weight;
  result->covariance_ok = solved.covariance_ok;
  result->covariance_note = solved.covariance_note;
  result->solver_report = solved.report;
  PercentageErrors(solved.model, features, cycles, &result->mape_percent,
                   &result->max_ape_percent);
  return Status::Ok();
}

Status TableFeatures(const ResultsTable& table, const FitOptions& options,
                     std::vector<FrameFeatures>* features,
                     std::vector<double>* cycles) {
  std::vector<std::string> chips;
  if (Status s = table.Texts("chip", &chips); !s.ok()) return s;
  if (Status s = table.Numbers(options.target, cycles); !s.ok()) return s;
  std::map<std::string, ChipConfig> configs;
  features->assign(table.row_count(), FrameFeatures());
  for (size_t r = 0; r < table.row_count(); ++r) {
    auto it = configs.find(chips[r]);
    if (it == configs.end()) {
      ChipConfig config;
      if (Status s = ResolveChipConfig(chips[r], options.configs_dir, &config);
          !s.ok()) {
        return Status::Error(table.source() + ":" +
                             std::to_string(table.Line(r)) +
                             ": column chip: " + s.message());
      }
      it = configs.emplace(chips[r], config).first;
    }
    if (Status s = FeaturesFromRow(table, r, it->second, &(*features)[r]);
        !s.ok())
      return s;
    if (!((*cycles)[r] > 0)) {
      return Status::Error(table.source() + ":" +
                           std::to_string(table.Line(r)) + ": column " +
                           options.target + ": " +
                           table.Cell(r, table.ColumnIndex(options.target)) +
                           " is not a positive number of cycles");
    }
  }
  return Status::Ok();
}

Status FitThroughputModel(const ResultsTable& table, const FitOptions& options,
                          FitResult* result) {
  std::vector<SplitSpec> specs;
  for (const std::string& name : options.splits) {
    SplitSpec spec;
    if (Status s = ParseSplit(name, &spec); !s.ok()) return s;
    if (!table.HasColumn(spec.column)) {
      return Status::Error(table.source() + ": no column " + spec.column +
                           " (split " + name + ")");
    }
    specs.push_back(spec);
  }
  std::vector<FrameFeatures> features;
  std::vector<double> cycles;
  if (Status s = TableFeatures(table, options, &features, &cycles); !s.ok())
    return s;
  if (Status s = FitFeatures(features, cycles, options, result); !s.ok()) {
    return Status::Error(table.source() + ": " + s.message());
  }
  result->splits.clear();
  for (const SplitSpec& spec : specs) {
    std::vector<std::string> values;
    if (Status s = table.Texts(spec.column, &values); !s.ok()) return s;
    const std::set<std::string> distinct(values.begin(), values.end());
    SplitResult split;
    split.name = spec.name;
    split.column = spec.column;
    if (distinct.size() < 2) {
      split.not_run = "column " + spec.column + " has " +
                      std::to_string(distinct.size()) +
                      " value; holding one out needs at least 2";
      result->splits.push_back(split);
      continue;
    }
    double sum = 0;
    size_t count = 0;
    split.predictions.assign(values.size(), 0.0);
    for (const std::string& held : distinct) {
      std::vector<FrameFeatures> train_f, test_f;
      std::vector<double> train_y, test_y;
      for (size_t r = 0; r < values.size(); ++r) {
        (values[r] == held ? test_f : train_f).push_back(features[r]);
        (values[r] == held ? test_y : train_y).push_back(cycles[r]);
      }
      Solved solved;
      if (Status s = Solve(train_f, train_y, options, false, &solved);
          !s.ok()) {
        return Status::Error(table.source() + ": split " + spec.name +
                             ", holding out " + held + ": " + s.message());
      }
      FoldResult fold;
      fold.held_out = held;
      fold.train_rows = train_f.size();
      fold.test_rows = test_f.size();
      PercentageErrors(solved.model, test_f, test_y, &fold.mape_percent,
                       &fold.max_ape_percent);
      for (size_t r = 0; r < values.size(); ++r) {
        if (values[r] == held)
          split.predictions[r] = solved.model.PredictCycles(features[r]);
      }
      sum += fold.mape_percent * double(fold.test_rows);
      count += fold.test_rows;
      split.max_ape_percent =
          std::max(split.max_ape_percent, fold.max_ape_percent);
      split.folds.push_back(fold);
    }
    split.mape_percent = count == 0 ? 0.0 : sum / double(count);
    result->splits.push_back(split);
  }
  return Status::Ok();
}

std::string FitResult::Summary() const {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line,
                "throughput model: %zu frames, MAPE %.3f%% (max %.3f%%) on the "
                "fitted frames, "
                "rms relative residual %.4f\n",
                rows, mape_percent, max_ape_percent, residual_sigma);
  out += line;
  for (int k = 0; k < kParameterCount; ++k) {
    const double se = model.standard_errors[size_t(k)];
    if (std::isnan(se)) {
      std::snprintf(
          line, sizeof line, "  %-30s %12.6g   (no error: held fixed)  %s\n",
          kParameters[k].name, model.values[size_t(k)], kParameters[k].unit);
    } else {
      std::snprintf(line, sizeof line, "  %-30s %12.6g +- %-10.3g %s\n",
                    kParameters[k].name, model.values[size_t(k)], se,
                    kParameters[k].unit);
    }
    out += line;
  }
  out += "  covariance: " + std::string(covariance_ok ? "" : "NOT computed: ") +
         covariance_note + "\n";
  for (const SplitResult& split : splits) {
    if (!split.not_run.empty()) {
      out += "held out, " + split.name + ": not run (" + split.not_run + ")\n";
      continue;
    }
    std::snprintf(line, sizeof line, "held out, %s: MAPE %.3f%% (max %.3f%%)\n",
                  split.name.c_str(), split.mape_percent,
                  split.max_ape_percent);
    out += line;
    for (const FoldResult& fold : split.folds) {
      std::snprintf(line, sizeof line,
                    "  %-40s %6zu frames  MAPE %7.3f%%  max %7.3f%%\n",
                    fold.held_out.c_str(), fold.test_rows, fold.mape_percent,
                    fold.max_ape_percent);
      out += line;
    }
  }
  return out;
}

}  // namespace vpsim::fit
