// The throughput model's fit: recovery of known parameters from synthetic
// frames, within the error Ceres' covariance gives them.
#include "fit/throughput_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vpsim::fit {
namespace {

// Known parameters, each well inside its bound.
ThroughputModel TrueModel() {
  ThroughputModel m;
  m.values[kBusCyclesPerIdealCycle] = 1.04;
  m.values[kBurstsPerPacket] = 0.6;
  m.values[kPacketOverheadPerNominal] = 1.8;
  m.values[kFetchCyclesPerIdealCycle] = 0.9;
  m.values[kCyclesPerTransformIssue] = 1.03;
  m.values[kCyclesPerVertexIssue] = 1.05;
  m.values[kCyclesPerLitVertexIssue] = 1.7;
  m.values[kCyclesPerWideLightIssue] = 18.0;
  m.values[kCyclesPerNarrowLightIssue] = 11.0;
  m.values[kIndexCyclesPerIdealCycle] = 0.99;
  m.values[kCyclesPerDraw] = 60.0;
  m.values[kSharpness] = 10.0;
  m.values[kBusSharpness] = 4.0;  // the bus overlaps compute less well
  return m;
}

// Frames where every term leads in some and ties in others: each term's
// size is drawn around a common scale, lighting is off in half the frames,
// index packets in a third.
std::vector<FrameFeatures> SyntheticFrames(size_t n, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<FrameFeatures> frames(n);
  for (FrameFeatures& f : frames) {
    const double scale = std::pow(10.0, 3.0 + 2.0 * u(*rng));
    auto around = [&] { return scale * (0.2 + 1.3 * u(*rng)); };
    f.bus_cycles = around();
    f.packets = std::floor(10 + 200 * u(*rng));
    // 0 to 4 cycles of transaction overhead.
    f.packet_overhead_cycles = f.packets * (std::floor(5 * u(*rng)) + 0.5);
    // Bursts of 32 bytes at 0.6 to 6 bytes per cycle.
    f.packet_burst_cycles = f.packets * 32 / (0.6 + 5.4 * u(*rng));
    f.fetch_cycles = around();
    f.transform_issues = around();
    f.vertex_issues = around();
    if (u(*rng) < 0.5) {
      f.lit_vertex_issues = around() / 2;
      f.wide_light_issues = around() / 40;
      f.narrow_light_issues = around() / 25;
    }
    f.index_bus_cycles = u(*rng) < 0.33 ? around() / 4 : 0.0;
    f.draws = std::floor(1 + 4 * u(*rng));
  }
  return frames;
}

TEST(ThroughputModelTest, RecoversKnownParametersWithinFourSigma) {
  std::mt19937_64 rng(20261213);
  const std::vector<FrameFeatures> frames = SyntheticFrames(400, &rng);
  const ThroughputModel truth = TrueModel();
  // 1% relative noise: the fit minimises relative residuals, so this is the
  // noise model its covariance assumes.
  constexpr double kNoise = 0.01;
  std::normal_distribution<double> noise(0.0, kNoise);
  std::vector<double> cycles;
  for (const FrameFeatures& f : frames)
    cycles.push_back(truth.PredictCycles(f) * (1 + noise(rng)));

  FitResult result;
  const Status s = FitFeatures(frames, cycles, FitOptions(), &result);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_TRUE(result.covariance_ok) << result.covariance_note;
  // The residual sigma estimates the noise: with n = 400 its relative
  // standard error is about 1/sqrt(2n) = 3.5%; 4 of them is 14%.
  EXPECT_NEAR(result.residual_sigma, kNoise, 0.14 * kNoise);
  for (int k = 0; k < kParameterCount; ++k) {
    SCOPED_TRACE(DescribeParameter(k).name);
    const double se = result.model.standard_errors[size_t(k)];
    ASSERT_TRUE(std::isfinite(se) && se > 0) << "standard error " << se;
    // 4 sigma: if the covariance is right, each estimate misses by more with
    // probability 6e-5, any of the 13 with 8e-4 (and the seed is fixed).
    EXPECT_LE(
        std::fabs(result.model.values[size_t(k)] - truth.values[size_t(k)]),
        4 * se)
        << "estimate " << result.model.values[size_t(k)] << " +- " << se
        << ", true " << truth.values[size_t(k)];
  }
}

TEST(ThroughputModelTest, NoiselessFramesAreFittedExactly) {
  std::mt19937_64 rng(7);
  const std::vector<FrameFeatures> frames = SyntheticFrames(120, &rng);
  const ThroughputModel truth = TrueModel();
  std::vector<double> cycles;
  for (const FrameFeatures& f : frames)
    cycles.push_back(truth.PredictCycles(f));
  FitResult result;
  // Without the prior toward the nominal costs, which pulls an estimate off
  // the truth by a little when the truth is not nominal.
  FitOptions options;
  options.prior_weight = 0;
  ASSERT_TRUE(FitFeatures(frames, cycles, options, &result).ok());
  // The solver stops at function_tolerance 1e-12 of the cost (half the sum of
  // squared relative residuals), so relative errors well under 1e-4.
  EXPECT_LT(result.max_ape_percent, 1e-2);
}

TEST(ThroughputModelTest, SmoothMaximumLiesBetweenMaximumAndSum) {
  ThroughputModel m = TrueModel();
  FrameFeatures f;
  f.transform_issues = 1000;
  f.vertex_issues = 1000;
  m.values[kCyclesPerDraw] = 0;
  const double tie = m.PredictCycles(f);
  // Two terms a < b: ||(a, b)||_p = a (1 + (b/a)^p)^(1/p), between b and a + b.
  EXPECT_NEAR(tie, 1030 * std::pow(1 + std::pow(1050.0 / 1030, 10), 0.1),
              1e-9 * tie);
  EXPECT_GT(tie, 1050);
  EXPECT_LT(tie, 1030 + 1050);
  f.draws = 2;
  m.values[kCyclesPerDraw] = 60;
  EXPECT_DOUBLE_EQ(m.PredictCycles(f), tie + 120);
}

TEST(ThroughputModelTest, BusMeetsTheComputeMaximumWithItsOwnSharpness) {
  ThroughputModel m = TrueModel();
  m.values[kCyclesPerDraw] = 0;
  FrameFeatures f;
  f.transform_issues = 1000;  // compute: 1030
  f.vertex_issues = 500;      // compute: 525, well below
  f.bus_cycles = 900;         // bus: 936
  const double c = 1030 * std::pow(1 + std::pow(525.0 / 1030, 10), 0.1);
  const double expected =
      c * std::pow(1 + std::pow(936.0 / c, 4), 0.25);  // q = 4 between them
  EXPECT_NEAR(m.PredictCycles(f), expected, 1e-9 * expected);
}

// Frames in which the unpacker never binds (its term a tenth of the
// others'): the frames say nothing of fetch_cycles_per_ideal_cycle. Without
// the prior the fit leaves it wherever the solver's path takes it; with it,
// it stays at its nominal 1, reported as held by the prior, and the
// parameters the frames decide are recovered as before.
TEST(ThroughputModelTest, PriorHoldsWhatTheFramesLeaveOpenAtItsNominalValue) {
  std::mt19937_64 rng(99);
  std::vector<FrameFeatures> frames = SyntheticFrames(300, &rng);
  for (FrameFeatures& f : frames) f.fetch_cycles = f.transform_issues / 10;
  const ThroughputModel truth = TrueModel();
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> cycles;
  for (const FrameFeatures& f : frames)
    cycles.push_back(truth.PredictCycles(f) * (1 + noise(rng)));
  FitResult with;
  ASSERT_TRUE(FitFeatures(frames, cycles, FitOptions(), &with).ok());
  // The prior's pull on a parameter the frames do not see is all there is:
  // the solver's tolerance (1e-12 of the cost) leaves it within 1e-4.
  EXPECT_NEAR(with.model.values[kFetchCyclesPerIdealCycle], 1.0, 1e-4);
  EXPECT_NE(with.covariance_note.find("fetch_cycles_per_ideal_cycle (not "
                                      "constrained by the data: its nominal "
                                      "value, by the prior)"),
            std::string::npos)
      << with.covariance_note;
  ASSERT_TRUE(with.covariance_ok) << with.covariance_note;
  for (int k : {int(kBusCyclesPerIdealCycle), int(kCyclesPerTransformIssue),
                int(kCyclesPerVertexIssue), int(kBusSharpness)}) {
    SCOPED_TRACE(DescribeParameter(k).name);
    const double se = with.model.standard_errors[size_t(k)];
    // 4 sigma, as in RecoversKnownParametersWithinFourSigma.
    EXPECT_LE(std::fabs(with.model.values[size_t(k)] - truth.values[size_t(k)]),
              4 * se);
  }
  FitOptions no_prior;
  no_prior.prior_weight = 0;
  FitResult without;
  ASSERT_TRUE(FitFeatures(frames, cycles, no_prior, &without).ok());
  EXPECT_EQ(without.covariance_note.find("by the prior"), std::string::npos);
  FitOptions bad;
  bad.prior_weight = -1;
  const Status s = FitFeatures(frames, cycles, bad, &without);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("prior weight"), std::string::npos);
}

TEST(ThroughputModelTest, TooFewRowsOrBadTargetsAreErrors) {
  std::vector<FrameFeatures> frames(5);
  std::vector<double> cycles(5, 100.0);
  FitResult result;
  Status s = FitFeatures(frames, cycles, FitOptions(), &result);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("at least 14"), std::string::npos) << s.message();
  std::mt19937_64 rng(1);
  frames = SyntheticFrames(30, &rng);
  cycles.assign(30, 100.0);
  cycles[4] = 0;
  s = FitFeatures(frames, cycles, FitOptions(), &result);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("row 4"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace vpsim::fit
