// fit.json: a fitted throughput model with what it was fitted on, read back
// by the fitted fidelity level (vpsim run --fidelity fitted --model FILE).
//
// Keys: format ("vpsim-fit"), version (2; version 1 had cycles_per_packet
// and no bus_sharpness), model (the formula), target, parameters [{name,
// value, standard_error (null: held fixed), unit, description}], fit {rows,
// mape_percent, max_ape_percent, residual_sigma, prior_weight, covariance_ok,
// covariance_note, jacobian, solver}, splits [{name, column,
// mape_percent, max_ape_percent, folds [{held_out, train_rows, test_rows,
// mape_percent, max_ape_percent}]}], features [{name, definition}], data
// {source, rows, workloads, chips, command}.
#ifndef VPSIM_FIT_MODEL_FILE_H_
#define VPSIM_FIT_MODEL_FILE_H_

#include <string>
#include <vector>

#include "core/status.h"
#include "fit/throughput_model.h"

namespace vpsim::fit {

struct FitProvenance {
  std::string source;   // the results table, or how it was generated
  std::string command;  // the command line that fitted it
  std::string target = "timing.frame_cycles";
  std::vector<std::string> workloads;  // distinct values of the workload column
  std::vector<std::string> chips;
};

std::string FitJsonText(const FitResult& result,
                        const FitProvenance& provenance);
Status WriteFitJson(const FitResult& result, const FitProvenance& provenance,
                    const std::string& path);
// Reads the parameters (the rest is for people and reports). Errors name the
// file and the key: not JSON, wrong format or version, a parameter missing,
// duplicated, unknown or not a finite number.
Status ReadModelFile(const std::string& path, ThroughputModel* model);

}  // namespace vpsim::fit

#endif  // VPSIM_FIT_MODEL_FILE_H_
