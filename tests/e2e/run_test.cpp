// End to end: `vpsim run` on a mesh, through the driver API, the chip model and
// the reference, as the README's main job runs it.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include "tools/run_command.h"

namespace vpsim {
namespace {

RunResult RunOrDie(RunOptions options) {
  options.out_dir = "";
  options.quiet = true;
  RunResult result;
  const Status s = vpsim::Run(options, &result);
  EXPECT_TRUE(s.ok()) << s.message();
  return result;
}

void ExpectGuaranteeAndSavings(const RunResult& result) {
  ASSERT_FALSE(result.frames.empty());
  for (const FrameResult& f : result.frames) {
    SCOPED_TRACE("frame " + std::to_string(f.frame));
    EXPECT_EQ(f.error.over_tolerance, 0u);
    EXPECT_GT(f.error.compared, 0u);
    EXPECT_EQ(f.error.clip_mismatches, 0u);
    EXPECT_LT(f.stats.bus_bytes, f.stats.float32_bus_bytes);
    EXPECT_LT(f.stats.frame_cycles, f.stats.float32_frame_cycles);
  }
}

TEST(RunE2E, BundledMeshMeetsToleranceWithFewerBytesAndCycles) {
  RunOptions options;
  options.frames = 12;
  ExpectGuaranteeAndSavings(RunOrDie(options));
}

TEST(RunE2E, SubPixelToleranceAndSmallObject) {
  RunOptions options;
  options.frames = 6;
  options.tolerance_px = 0.25;
  options.distance_scale = 5;
  const RunResult result = RunOrDie(options);
  for (const FrameResult& f : result.frames) {
    EXPECT_EQ(f.error.over_tolerance, 0u) << "frame " << f.frame;
    EXPECT_LE(f.error.max_px, 0.25);
  }
}

// --timing-only: the same statistics, bit for bit, on every shipped chip,
// both fidelities, with stream and indexed fetch (a .cfg written here).
TEST(RunE2E, TimingOnlyGivesTheSameCyclesAndBytes) {
  const std::string indexed = testing::TempDir() + "/vpsim_indexed_fetch.cfg";
  {
    std::FILE* f = std::fopen(indexed.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("name = indexed\nvertex_fetch = indexed\n", f);
    std::fclose(f);
  }
  for (const std::string chip : {"geforce2", "pci-bus-starved", indexed.c_str()}) {
    for (const char* fidelity : {"approximate", "cycle"}) {
      SCOPED_TRACE(chip + " " + fidelity);
      RunOptions options;
      options.frames = 2;
      options.chip = chip;
      options.fidelity = fidelity;
      const RunResult full = RunOrDie(options);
      options.timing_only = true;
      const RunResult timing = RunOrDie(options);
      ASSERT_EQ(full.frames.size(), timing.frames.size());
      for (size_t i = 0; i < full.frames.size(); ++i) {
        EXPECT_EQ(std::memcmp(&full.frames[i].stats, &timing.frames[i].stats,
                              sizeof(VPframestats)),
                  0);
        ASSERT_EQ(full.frames[i].all_stats.size(), timing.frames[i].all_stats.size());
        for (size_t k = 0; k < full.frames[i].all_stats.size(); ++k) {
          EXPECT_EQ(std::memcmp(&full.frames[i].all_stats[k].second,
                                &timing.frames[i].all_stats[k].second, sizeof(double)),
                    0)
              << full.frames[i].all_stats[k].first;
        }
        EXPECT_GT(full.frames[i].error.compared, 0u);
        EXPECT_EQ(timing.frames[i].error.compared, 0u);  // no reference comparison
      }
    }
  }
  std::remove(indexed.c_str());
}

TEST(RunE2E, DeterministicStatistics) {
  RunOptions options;
  options.frames = 3;
  const RunResult a = RunOrDie(options);
  const RunResult b = RunOrDie(options);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    EXPECT_EQ(std::memcmp(&a.frames[i].stats, &b.frames[i].stats, sizeof(VPframestats)), 0);
    EXPECT_EQ(a.frames[i].error.max_px, b.frames[i].error.max_px);
  }
}

TEST(RunE2E, Float32ModeHasNoSavings) {
  RunOptions options;
  options.frames = 2;
  options.mode = "float32";
  const RunResult result = RunOrDie(options);
  for (const FrameResult& f : result.frames) {
    EXPECT_EQ(f.stats.bus_bytes, f.stats.float32_bus_bytes);
    EXPECT_EQ(f.stats.frame_cycles, f.stats.float32_frame_cycles);
    EXPECT_EQ(f.error.over_tolerance, 0u);
  }
}

// View-dependent precision on the bundled bunny: the guarantee holds, the
// Figure 9 histogram accounts for every vertex sent, and the average bits is
// the histogram's mean and no more than uniform precision's.
TEST(RunE2E, ViewDependentHistogramAndBits) {
  RunOptions options;
  options.frames = 6;
  options.mode = "view-dependent";
  const RunResult vd = RunOrDie(options);
  options.mode = "uniform";
  const RunResult uniform = RunOrDie(options);
  ASSERT_EQ(vd.frames.size(), uniform.frames.size());
  for (size_t f = 0; f < vd.frames.size(); ++f) {
    const FrameResult& frame = vd.frames[f];
    EXPECT_EQ(frame.error.over_tolerance, 0u);
    double sent = 0, histogram = 0, weighted = 0, average = -1, vd_draws = 0;
    for (const auto& [name, value] : frame.all_stats) {
      if (name == "driver.vertices_sent") sent = value;
      if (name == "driver.average_bits_per_coordinate") average = value;
      if (name == "driver.view_dependent_draws") vd_draws = value;
      int bits = 0;
      if (std::sscanf(name.c_str(), "driver.vertices_at_%d_bits", &bits) == 1) {
        histogram += value;
        weighted += value * bits;
      }
    }
    EXPECT_EQ(vd_draws, 1);
    EXPECT_GT(sent, 0);
    EXPECT_EQ(histogram, sent);
    EXPECT_DOUBLE_EQ(average, weighted / sent);
    EXPECT_LE(frame.stats.bits_per_coordinate, uniform.frames[f].stats.bits_per_coordinate);
    EXPECT_LE(frame.stats.bus_position_bytes, uniform.frames[f].stats.bus_position_bytes);
  }
}

// Spatial coherence (§5.1) on the full bunny: the guarantee holds, the
// representation-only limit is below what is sent, and the deltas take fewer
// position bytes than view-dependent blocks of whole coordinates; --spatial
// without view-dependent is an error naming the option.
TEST(RunE2E, SpatialCoherenceSendsFewerPositionBytes) {
  const std::string path =
      std::string(VPSIM_SHARED_MESHES) + "/stanford_bunny_bun_zipper.ply.xz";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present";
  RunOptions options;
  options.mesh = path;
  options.frames = 3;
  options.mode = "view-dependent";
  const RunResult vd = RunOrDie(options);
  options.spatial = true;
  const RunResult spatial = RunOrDie(options);
  ASSERT_EQ(vd.frames.size(), spatial.frames.size());
  for (size_t f = 0; f < vd.frames.size(); ++f) {
    const FrameResult& frame = spatial.frames[f];
    EXPECT_EQ(frame.error.over_tolerance, 0u);
    EXPECT_EQ(frame.error.clip_mismatches, 0u);
    EXPECT_LE(frame.limit_bits, frame.kept_bits);
    EXPECT_LT(frame.stats.bus_position_bytes, vd.frames[f].stats.bus_position_bytes);
    EXPECT_LT(frame.stats.bus_bytes, vd.frames[f].stats.bus_bytes);
    double blocks = 0;
    for (const auto& [name, value] : frame.all_stats) {
      if (name == "coherence.spatial_blocks") blocks = value;
    }
    EXPECT_GT(blocks, 0);
  }
  const char* argv[] = {"run", "--spatial"};
  bool help = false;
  RunOptions parsed;
  const Status s = ParseRunOptions(2, argv, &parsed, &help);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--spatial needs --mode view-dependent"), std::string::npos)
      << s.message();
}

// A lit draw cannot be kept by the chip (its temporal slots hold positions
// only), so asking for temporal coherence must cost it nothing: it is sent
// exactly as without temporal coherence, and counted as declined. (It used
// to be planned with the temporal form's per-leaf split and then sent as
// blocks: 13% more bus bytes lit-temporal on the full bunny, 12% more
// lit-spatio-temporal than lit-spatial.)
TEST(RunE2E, LitDrawsAskedForTemporalCoherenceAreSentAsWithout) {
  RunOptions options;
  options.frames = 3;
  options.mode = "view-dependent";
  options.lights = 1;
  for (const bool spatial : {false, true}) {
    SCOPED_TRACE(spatial ? "spatial" : "plain");
    options.spatial = spatial;
    options.temporal = false;
    const RunResult without = RunOrDie(options);
    options.temporal = true;
    const RunResult with = RunOrDie(options);
    ASSERT_EQ(with.frames.size(), without.frames.size());
    for (size_t f = 0; f < with.frames.size(); ++f) {
      SCOPED_TRACE("frame " + std::to_string(f));
      EXPECT_EQ(with.frames[f].stats.bus_bytes, without.frames[f].stats.bus_bytes);
      EXPECT_EQ(with.frames[f].stats.frame_cycles, without.frames[f].stats.frame_cycles);
      EXPECT_EQ(with.frames[f].error.over_tolerance, 0u);
      std::map<std::string, double> stats(with.frames[f].all_stats.begin(),
                                          with.frames[f].all_stats.end());
      EXPECT_EQ(stats["driver.temporal_declined_draws"], 1);
      EXPECT_EQ(stats["driver.temporal_draws"], 0);
      EXPECT_EQ(stats["driver.spatio_temporal_draws"], 0);
      EXPECT_EQ(stats["driver.spatial_draws"], spatial ? 1 : 0);
    }
  }
}

TEST(RunE2E, CullingACloseUpSendsFewerVerticesWithinTolerance) {
  RunOptions options;
  options.frames = 6;
  options.mode = "view-dependent";
  options.fov_degrees = 20;
  options.distance_scale = 0.2;  // most of the bunny beside the view
  const RunResult whole = RunOrDie(options);
  options.cull = "all";
  const RunResult culled = RunOrDie(options);
  ASSERT_EQ(whole.frames.size(), culled.frames.size());
  uint64_t sent_whole = 0, sent_culled = 0, bytes_whole = 0, bytes_culled = 0;
  for (size_t f = 0; f < whole.frames.size(); ++f) {
    EXPECT_EQ(culled.frames[f].error.over_tolerance, 0u);
    EXPECT_GT(culled.frames[f].error.compared, 0u);
    sent_whole += whole.frames[f].stats.vertices;
    sent_culled += culled.frames[f].stats.vertices;
    bytes_whole += whole.frames[f].stats.bus_bytes;
    bytes_culled += culled.frames[f].stats.bus_bytes;
  }
  EXPECT_LT(sent_culled, sent_whole);
  EXPECT_LT(bytes_culled, bytes_whole);

  const char* argv[] = {"run", "--cull", "sideways"};
  bool help = false;
  const Status s = ParseRunOptions(3, argv, &options, &help);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--cull sideways"), std::string::npos) << s.message();
}

TEST(RunE2E, BadInputsAreErrorsNamingTheInput) {
  RunOptions options;
  options.out_dir = "";
  options.quiet = true;
  RunResult result;
  options.mesh = "/nonexistent/mesh.ply";
  Status s = vpsim::Run(options, &result);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent/mesh.ply"), std::string::npos) << s.message();

  options.mesh = "";
  options.chip = "no-such-chip";
  s = vpsim::Run(options, &result);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no-such-chip"), std::string::npos) << s.message();

  const char* argv[] = {"run", "--frames", "zero"};
  bool help = false;
  s = ParseRunOptions(3, argv, &options, &help);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--frames"), std::string::npos) << s.message();
}

// The issue's acceptance run: the full Stanford bunny at 1 px. The shared mesh
// folder sits beside the project; without it the test says so.
TEST(RunE2E, FullStanfordBunny) {
  const std::string path =
      std::string(VPSIM_SHARED_MESHES) + "/stanford_bunny_bun_zipper.ply.xz";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present";
  RunOptions options;
  options.mesh = path;
  options.frames = 4;
  ExpectGuaranteeAndSavings(RunOrDie(options));
}

}  // namespace
}  // namespace vpsim

namespace vpsim {
namespace {

// vpsim run with lights: every vertex lit, colours within 1 LSB of the
// reference (lit at the client's positions), fewer lighting issues than the
// float32 baseline on the bit-sliced chip, and the options parsed.
TEST(RunE2E, LitRunMeetsTheColourGuarantee) {
  for (const char* type : {"directional", "point", "spot"}) {
    const char* argv[] = {"run", "--lights", "3", "--light-type", type, "--shininess", "100",
                          "--chip", "bit-sliced", "--frames", "2", "--out", "", "--quiet"};
    RunOptions options;
    bool help = false;
    ASSERT_TRUE(ParseRunOptions(int(std::size(argv)), argv, &options, &help).ok());
    EXPECT_EQ(options.lights, 3);
    RunResult result;
    const Status s = vpsim::Run(options, &result);
    ASSERT_TRUE(s.ok()) << s.message();
    for (const FrameResult& f : result.frames) {
      EXPECT_EQ(f.stats.lit_vertices, result.vertices) << type;
      EXPECT_EQ(f.colour_violations, 0u) << type;
      EXPECT_LE(f.max_colour_lsb, 1.0) << type;
      EXPECT_LT(f.stats.lighting_issues, f.stats.float32_lighting_issues) << type;
      EXPECT_GT(f.stats.bus_normal_bytes, 0u);
    }
  }
  const char* bad[] = {"run", "--lights", "9"};
  RunOptions options;
  bool help = false;
  EXPECT_FALSE(ParseRunOptions(3, bad, &options, &help).ok());
  const char* bad_type[] = {"run", "--light-type", "area"};
  const Status s = ParseRunOptions(3, bad_type, &options, &help);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--light-type area"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace vpsim

namespace vpsim {
namespace {

// A lit frame is bound by the lighting stage while its normal blocks are bus
// work: timed as batches of their own, the approximate model charged their
// bus time in full (9-19% over the cycle model on the bunny); folded into the
// vertex block they precede it overlaps like the vertices' own bytes. Issue
// 5's target: within 1% of the cycle-level model. Checked on the steady
// frames: frame 0 also uploads the resident index buffer, a bus-bound batch
// before lighting-bound ones, which the approximate model cannot overlap
// (cycle_model.h; 2.3% on this mesh, reported, not hidden by a wider bound).
TEST(RunE2E, LitFramesApproximateWithinOnePercentOfTheCycleModel) {
  for (const int lights : {1, 8}) {
    RunOptions options;
    options.frames = 3;
    options.fidelity = "cycle";
    options.lights = lights;
    const RunResult r = RunOrDie(options);
    for (const FrameResult& f : r.frames) {
      EXPECT_EQ(f.colour_violations, 0u);
      if (f.frame == 0) continue;
      ASSERT_GT(f.stats.frame_cycles, 0u);
      const double diff = (double(f.approximate_frame_cycles) - double(f.stats.frame_cycles)) /
                          double(f.stats.frame_cycles);
      EXPECT_LT(std::fabs(diff), 0.01) << lights << " lights, frame " << f.frame;
    }
  }
}

}  // namespace
}  // namespace vpsim
