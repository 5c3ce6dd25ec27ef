// A fit.json holding the model's initial parameters (ThroughputModel::Initial),
// for tests that need the fitted level to run rather than to be accurate.
#ifndef VPSIM_TESTS_FIT_FIT_TEST_UTIL_H_
#define VPSIM_TESTS_FIT_FIT_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <string>

#include "fit/model_file.h"
#include "fit/throughput_model.h"

namespace vpsim {

// Writes it as `path` and returns the path; a failed write fails the test.
inline std::string WriteInitialModelFile(const std::string& path) {
  fit::FitResult result;
  result.model = fit::ThroughputModel::Initial();
  const Status s = fit::WriteFitJson(result, fit::FitProvenance(), path);
  EXPECT_TRUE(s.ok()) << s.message();
  return path;
}

}  // namespace vpsim

#endif  // VPSIM_TESTS_FIT_FIT_TEST_UTIL_H_
