// Sweep specs (sweep/spec.h) and their grids (sweep/grid.h): the schema's
// errors name file:line: key, the canonical form ignores formatting, the
// expansion order, the skips and the size limit.
#include "sweep/spec.h"

#include <gtest/gtest.h>

#include "sweep/grid.h"

namespace vpsim::sweep {
namespace {

// Relative paths resolve against the spec's folder: the source tree's sweeps/.
const std::string kPath = std::string(VPSIM_SOURCE_DIR) + "/sweeps/test.yaml";

Spec ParseOrDie(const std::string& text) {
  Spec spec;
  const Status s = ParseSpec(text, kPath, &spec);
  EXPECT_TRUE(s.ok()) << s.message();
  return spec;
}

std::string ErrorOf(const std::string& text) {
  Spec spec;
  const Status s = ParseSpec(text, kPath, &spec);
  EXPECT_FALSE(s.ok()) << text;
  return s.message();
}

TEST(SweepSpec, DefaultsFillEveryAxis) {
  const Spec spec = ParseOrDie("workloads: bundled\n");
  ASSERT_EQ(spec.workloads.size(), 1u);
  EXPECT_EQ(spec.workloads[0].path, "");
  EXPECT_EQ(spec.chips[0].text, "geforce2");
  EXPECT_EQ(spec.modes, std::vector<std::string>{"uniform"});
  EXPECT_EQ(spec.frames, 36);
  EXPECT_FALSE(spec.frames_given);
  EXPECT_EQ(spec.width, std::vector<int>{1024});
}

TEST(SweepSpec, YamlAndJsonFormsHaveOneCanonicalText) {
  const Spec yaml = ParseOrDie(
      "# a comment\nmodes: [uniform, float32]\nworkloads: bundled\n"
      "tolerances_px: [1.0, 0.5]\nframes: 2\n");
  const Spec json = ParseOrDie(
      R"({"workloads": ["bundled"], "frames": 2, "modes": ["uniform", "float32"],
          "tolerances_px": [1, 0.50], "max_points": 10})");
  EXPECT_EQ(CanonicalText(yaml), CanonicalText(json));
  EXPECT_EQ(CanonicalHash(CanonicalText(yaml)),
            CanonicalHash(CanonicalText(json)));
  EXPECT_NE(CanonicalText(yaml).find("tolerances_px: 1; 0.5\n"),
            std::string::npos);
  const Spec other = ParseOrDie(
      "workloads: bundled\nmodes: [float32, uniform]\nframes: 2\n"
      "tolerances_px: [1.0, 0.5]\n");
  // The order of an axis is the order of the grid: a different spec.
  EXPECT_EQ(DescribeDifference(CanonicalText(yaml), CanonicalText(other)),
            "modes: was 'uniform; float32', now 'float32; uniform'");
}

TEST(SweepSpec, ErrorsNameFileLineAndKey) {
  EXPECT_EQ(ErrorOf("workloads: bundled\ncolor_bits: 8\n")
                .substr(0, kPath.size() + 16),
            kPath + ":2: color_bits: ");
  EXPECT_NE(ErrorOf("workloads: bundled\ncolor_bits: 8\n").find("unknown key"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("workloads: bundled\ntolerances_px:\n  - 1\n  - fine\n"),
            kPath +
                ":4: tolerances_px[1]: expected a number in [1.52588e-05, "
                "1e+06], got "
                "'fine'");
  EXPECT_EQ(ErrorOf("workloads: bundled\nlights: [0, 9]\n"),
            kPath + ":2: lights[1]: expected an integer in [0, 8], got '9'");
  EXPECT_EQ(ErrorOf("workloads: bundled\nlights: [2, 2]\n"),
            kPath + ":2: lights[1]: repeated value '2'");
  EXPECT_EQ(ErrorOf("workloads: bundled\nwidth: \"128\"\n"),
            kPath + ":2: width: expected an integer, got '128'");
  EXPECT_EQ(
      ErrorOf("workloads: bundled\nmodes: [uniform, fast]\n"),
      kPath +
          ":2: modes[1]: expected one of uniform, view-dependent, float32, got "
          "'fast'");
  EXPECT_EQ(ErrorOf("workloads: bundled\nmodes: []\n"),
            kPath + ":2: modes: an empty list (give at least one value)");
  EXPECT_EQ(
      ErrorOf("frames: 2\n"),
      kPath + ":1: workloads: required (mesh files, scene files or bundled)");
  EXPECT_NE(ErrorOf("workloads: [bundled, no_such.ply]\n")
                .find(":1: workloads[1]: cannot read " +
                      std::string(VPSIM_SOURCE_DIR) + "/sweeps/no_such.ply"),
            std::string::npos);
  EXPECT_NE(ErrorOf("workloads: bundled\nchips: [geforce2, geforce9]\n")
                .find(":2: chips[1]: "),
            std::string::npos);
  EXPECT_NE(ErrorOf("workloads: [bundled\n").find("YAML syntax"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("workloads: bundled\nframes: 0\n"),
            kPath + ":2: frames: expected an integer in [1, 1000000], got '0'");
}

TEST(SweepGrid, CanonicalOrderLastAxisFastest) {
  const Spec spec = ParseOrDie(
      "workloads: bundled\nchips: [geforce2, wide-simd]\ntolerances_px: [0.5, "
      "1]\n"
      "width: 128\nheight: 64\nframes: 1\n");
  Grid grid;
  ASSERT_TRUE(ExpandGrid(spec, &grid).ok());
  ASSERT_EQ(grid.points.size(), 4u);
  EXPECT_EQ(grid.points[0].key,
            "bundled/geforce2/uniform/none/cull-none/l0/c8/t0.5/approximate/"
            "128x64/d1");
  EXPECT_EQ(
      grid.points[1].key,
      "bundled/geforce2/uniform/none/cull-none/l0/c8/t1/approximate/128x64/d1");
  EXPECT_EQ(grid.points[2].options.chip, "wide-simd");
  EXPECT_EQ(grid.points[2].options.tolerance_px, 0.5);
  EXPECT_EQ(grid.points[3].index, 3);
  EXPECT_EQ(grid.points[3].options.out_dir, "");
  EXPECT_TRUE(grid.points[3].options.quiet);
  EXPECT_EQ(grid.skipped_total(), 0);
}

TEST(SweepGrid, CoherenceAndCullWithoutViewDependentAreSkippedAndCounted) {
  const Spec spec = ParseOrDie(
      "workloads: bundled\nmodes: [uniform, view-dependent]\n"
      "coherence: [spatial, temporal, spatial+temporal]\ncull: [none, all]\n");
  Grid grid;
  ASSERT_TRUE(ExpandGrid(spec, &grid).ok());
  // uniform runs once, as coherence none and cull none; view-dependent 3 x 2.
  EXPECT_EQ(grid.combinations, 12);
  ASSERT_EQ(grid.points.size(), 7u);
  EXPECT_EQ(grid.points[0].axis_cells[3], "none");
  EXPECT_FALSE(grid.points[0].options.spatial);
  ASSERT_EQ(grid.skipped.size(), 1u);
  EXPECT_EQ(grid.skipped[0].first, "coherence needs mode view-dependent");
  EXPECT_EQ(grid.skipped[0].second, 5);
  EXPECT_TRUE(grid.points[5].options.spatial);
  EXPECT_TRUE(grid.points[5].options.temporal);
  EXPECT_EQ(grid.points[6].options.cull, "all");
}

TEST(SweepGrid, ASceneSetsItsOwnLightsAndViewport) {
  const Spec spec = ParseOrDie(
      "workloads: [bundled, ../scenes/lit_small.yaml]\nlights: [0, 2]\n"
      "width: [64, 128]\nmodes: [uniform, float32]\n");
  Grid grid;
  ASSERT_TRUE(ExpandGrid(spec, &grid).ok());
  // bundled: 2 modes x 2 lights x 2 widths; the scene: 2 modes.
  ASSERT_EQ(grid.points.size(), 10u);
  const Point& scene = grid.points[8];
  EXPECT_EQ(scene.key,
            "lit_small/geforce2/uniform/-/cull--/l-/c-/t-/approximate/-x-/d-");
  EXPECT_EQ(scene.axis_cells[5], "");  // lights
  EXPECT_EQ(scene.axis_cells[0], "../scenes/lit_small.yaml");
  EXPECT_NE(scene.options.scene.find("scenes/lit_small.yaml"),
            std::string::npos);
  // frames not given: the scene's own path.
  EXPECT_EQ(scene.options.flags_given,
            (std::vector<std::string>{"--chip", "--mode", "--fidelity"}));
  EXPECT_EQ(grid.skipped_total(), 6);
  EXPECT_EQ(grid.skipped[0].first, "a scene sets its own width");  // first seen
}

TEST(SweepGrid, RefusesAGridOverMaxPointsBeforeExpanding) {
  const Spec spec = ParseOrDie(
      "workloads: bundled\nlights: [0, 1, 2, 3]\ncolour_bits: [4, 8, "
      "12]\nmax_points: 11\n");
  Grid grid;
  const Status s = ExpandGrid(spec, &grid);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(
      s.message().find(
          kPath + ": the grid (1 x 1 x 1 x 1 x 1 x 4 x 3 x 1 x 1 x 1 x 1 x "
                  "1) has more than 11 combinations (max_points)"),
      std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace vpsim::sweep
