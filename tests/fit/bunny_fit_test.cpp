// A real fit: frames measured on the bundled bunny (vpsim::Run, cycle
// fidelity) over the shipped chips and the generator's settings, written as
// a results table, read back and fitted; and the errors bad tables give.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fit/model_file.h"
#include "fit/results_table.h"
#include "fit/throughput_model.h"
#include "tools/fit_command.h"
#include "tools/run_command.h"

namespace vpsim {
namespace {

// Three frames per run: the first uploads the index buffer, the others do
// not, so both kinds of frame are in the table.
const fit::ResultsTable& BunnyTable() {
  static const fit::ResultsTable table = [] {
    FitDataOptions data;
    data.frames = 3;
    fit::ResultsTable t;
    const Status s = GenerateFitTable(data, &t);
    EXPECT_TRUE(s.ok()) << s.message();
    return t;
  }();
  return table;
}

fit::FitOptions Options() {
  fit::FitOptions o;
  o.configs_dir = ConfigsDir();
  return o;
}

TEST(BunnyFitTest, FitsTheShippedChipsAndHoldsOutEachChip) {
  const fit::ResultsTable& table = BunnyTable();
  ASSERT_EQ(table.row_count(), 4u * DefaultFitSettings().size() * 3u);
  fit::FitResult result;
  const Status s = fit::FitThroughputModel(table, Options(), &result);
  ASSERT_TRUE(s.ok()) << s.message();
  std::printf("%s", result.Summary().c_str());
  EXPECT_TRUE(result.covariance_ok) << result.covariance_note;
  // The aim for held-out frames (3%) as a bound on the frames it was
  // fitted on.
  EXPECT_LT(result.mape_percent, 3.0);
  ASSERT_EQ(result.splits.size(), 2u);
  // One mesh: nothing to hold out.
  EXPECT_EQ(result.splits[0].name, "leave-one-mesh-out");
  EXPECT_FALSE(result.splits[0].not_run.empty());
  EXPECT_EQ(result.splits[1].name, "leave-one-chip-out");
  ASSERT_EQ(result.splits[1].folds.size(), 4u);
  for (const fit::FoldResult& fold : result.splits[1].folds) {
    EXPECT_EQ(fold.test_rows, DefaultFitSettings().size() * 3u);
    EXPECT_EQ(fold.train_rows, 3 * fold.test_rows);
    EXPECT_TRUE(std::isfinite(fold.mape_percent));
  }
}

// The rows of a table whose chip is not `chip`.
fit::ResultsTable Without(const fit::ResultsTable& table,
                          const std::string& chip) {
  fit::ResultsTable out(table.columns(), "without-" + chip);
  const int column = table.ColumnIndex("chip");
  for (size_t r = 0; r < table.row_count(); ++r) {
    if (table.Cell(r, column) == chip) continue;
    std::vector<std::string> cells;
    for (size_t c = 0; c < table.columns().size(); ++c)
      cells.push_back(table.Cell(r, int(c)));
    out.AddRow(std::move(cells));
  }
  return out;
}

// geforce2, wide-simd and bit-sliced share one bus (32-byte bursts at
// 5.33 bytes a cycle) and one unpacker: on their frames a packet's lost half
// burst and its transaction overhead are the same multiple of the packet
// count, so the frames cannot split the per-packet cost between them (the
// Jacobian is rank-deficient), and the unpacker never binds. Holding out
// pci-bus-starved, whose bus differs, is where that split and the unpack
// cost are extrapolated; the prior keeps them at the costs the chips'
// configurations give instead of wherever the solver wanders.
TEST(BunnyFitTest, PriorDecidesWhatChipsSharingABusLeaveOpen) {
  const fit::ResultsTable table = Without(BunnyTable(), "pci-bus-starved");
  fit::FitOptions options = Options();
  options.splits.clear();
  options.prior_weight = 0;
  fit::FitResult without;
  ASSERT_TRUE(fit::FitThroughputModel(table, options, &without).ok());
  EXPECT_FALSE(without.covariance_ok) << without.covariance_note;
  options.prior_weight = fit::FitOptions().prior_weight;
  fit::FitResult with;
  ASSERT_TRUE(fit::FitThroughputModel(table, options, &with).ok());
  std::printf("%s", with.Summary().c_str());
  EXPECT_TRUE(with.covariance_ok) << with.covariance_note;
  // Not seen by the frames: its nominal value to the solver's tolerance.
  EXPECT_NEAR(with.model.values[fit::kFetchCyclesPerIdealCycle], 1.0, 1e-4);
}

// What `vpsim report --small` fits: the bundled bunny, 2 frames, the
// report's grid. Held out, each chip is predicted from the other three
// within the aim.
TEST(BunnyFitTest, ReportGridMeetsTheAimHoldingOutEachChip) {
  FitDataOptions data;
  data.frames = 2;
  data.settings = ReportFitSettings();
  fit::ResultsTable table;
  Status s = GenerateFitTable(data, &table);
  ASSERT_TRUE(s.ok()) << s.message();
  fit::FitOptions options = Options();
  options.splits = {"leave-one-chip-out"};
  fit::FitResult result;
  s = fit::FitThroughputModel(table, options, &result);
  ASSERT_TRUE(s.ok()) << s.message();
  std::printf("%s", result.Summary().c_str());
  ASSERT_EQ(result.splits.size(), 1u);
  EXPECT_LT(result.splits[0].mape_percent, 3.0);
  ASSERT_EQ(result.splits[0].folds.size(), 4u);
  EXPECT_EQ(result.splits[0].predictions.size(), table.row_count());
}

TEST(BunnyFitTest, TableAndFitAreDeterministicThroughTheCsvFile) {
  const fit::ResultsTable& table = BunnyTable();
  const std::string path = testing::TempDir() + "/vpsim_bunny_results.csv";
  ASSERT_TRUE(fit::WriteResultsCsv(table, path).ok());
  fit::ResultsTable back;
  ASSERT_TRUE(fit::ReadResultsCsv(path, &back).ok());
  EXPECT_EQ(fit::ResultsCsvText(back), fit::ResultsCsvText(table));
  fit::FitOptions options = Options();
  options.splits.clear();
  fit::FitResult a, b;
  ASSERT_TRUE(fit::FitThroughputModel(table, options, &a).ok());
  ASSERT_TRUE(fit::FitThroughputModel(back, options, &b).ok());
  for (int k = 0; k < fit::kParameterCount; ++k) {
    EXPECT_EQ(a.model.values[size_t(k)], b.model.values[size_t(k)]);
  }
  // fit.json gives the parameters back exactly (shortest round-trip text).
  const std::string json = testing::TempDir() + "/vpsim_bunny_fit.json";
  ASSERT_TRUE(fit::WriteFitJson(a, fit::FitProvenance(), json).ok());
  fit::ThroughputModel read;
  const Status s = fit::ReadModelFile(json, &read);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(read.values, a.model.values);
}

// A copy of the bunny table with one cell replaced (or a column dropped).
fit::ResultsTable Edited(const std::string& column, const std::string& cell,
                         bool drop) {
  const fit::ResultsTable& table = BunnyTable();
  std::vector<std::string> columns;
  for (const std::string& c : table.columns()) {
    if (!(drop && c == column)) columns.push_back(c);
  }
  fit::ResultsTable out(columns, "edited.csv");
  for (size_t r = 0; r < table.row_count(); ++r) {
    std::vector<std::string> cells;
    for (size_t c = 0; c < table.columns().size(); ++c) {
      if (table.columns()[c] == column) {
        if (drop) continue;
        cells.push_back(r == 5 ? cell : table.Cell(r, int(c)));
      } else {
        cells.push_back(table.Cell(r, int(c)));
      }
    }
    out.AddRow(cells);
  }
  return out;
}

TEST(BunnyFitTest, BadTablesNameFileLineAndColumn) {
  fit::FitResult result;
  Status s = fit::FitThroughputModel(Edited("bus.packets", "", true), Options(),
                                     &result);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "edited.csv: no column bus.packets");
  // Row 5 is on line 7 (the header is line 1).
  s = fit::FitThroughputModel(Edited("bus.total_bytes", "lots", false),
                              Options(), &result);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(),
            "edited.csv:7: column bus.total_bytes: 'lots' is not a number");
  s = fit::FitThroughputModel(Edited("timing.frame_cycles", "0", false),
                              Options(), &result);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("edited.csv:7: column timing.frame_cycles"),
            std::string::npos)
      << s.message();
  s = fit::FitThroughputModel(Edited("chip", "geforce9", false), Options(),
                              &result);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(
                "edited.csv:7: column chip: unknown chip config \"geforce9\""),
            std::string::npos)
      << s.message();
  fit::FitOptions options = Options();
  options.splits = {"leave-two-out"};
  s = fit::FitThroughputModel(BunnyTable(), options, &result);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("split leave-two-out"), std::string::npos)
      << s.message();
  options.splits = {"leave-one-out:nosuch"};
  s = fit::FitThroughputModel(BunnyTable(), options, &result);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(),
            "generated: no column nosuch (split leave-one-out:nosuch)");
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

TEST(ModelFileTest, FormulaNamesEveryParameter) {
  fit::FitResult result;
  result.model = fit::ThroughputModel::Initial();
  const std::string text = fit::FitJsonText(result, fit::FitProvenance());
  const size_t begin = text.find("\"model\": ");
  const std::string formula =
      text.substr(begin, text.find('\n', begin) - begin);
  for (int k = 0; k < fit::kParameterCount; ++k) {
    EXPECT_NE(formula.find(fit::DescribeParameter(k).name), std::string::npos)
        << fit::DescribeParameter(k).name;
  }
}

TEST(ModelFileTest, BadModelFilesNameFileAndKey) {
  const std::string dir = testing::TempDir();
  fit::ThroughputModel m;
  fit::FitResult result;
  result.model = fit::ThroughputModel::Initial();
  const std::string good = fit::FitJsonText(result, fit::FitProvenance());

  WriteFile(dir + "/m1.json", "{\"format\": \"vpsim-fit\", [");
  Status s = fit::ReadModelFile(dir + "/m1.json", &m);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(dir + "/m1.json:1: not JSON"), std::string::npos)
      << s.message();

  std::string text = good;
  text.replace(text.find("vpsim-fit"), 9, "other-fit");
  WriteFile(dir + "/m2.json", text);
  s = fit::ReadModelFile(dir + "/m2.json", &m);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), dir + "/m2.json: key format: expected \"vpsim-fit\"");

  text = good;
  text.replace(text.find("\"sharpness\""), 11, "\"sharpnes\"");
  WriteFile(dir + "/m3.json", text);
  s = fit::ReadModelFile(dir + "/m3.json", &m);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(),
            dir + "/m3.json: parameters[11]: unknown parameter sharpnes");

  text = good;
  const size_t at = text.find("\"value\": ", text.find("\"cycles_per_draw\""));
  text.replace(at, 11, "\"value\": \"x\"");
  WriteFile(dir + "/m4.json", text);
  s = fit::ReadModelFile(dir + "/m4.json", &m);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), dir +
                             "/m4.json: parameters[10]: key value of "
                             "cycles_per_draw: not a finite number");

  text = good;
  text.replace(text.find("\"version\": 2"), 12, "\"version\": 1");
  WriteFile(dir + "/m5.json", text);
  s = fit::ReadModelFile(dir + "/m5.json", &m);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(dir + "/m5.json: key version: expected 2 "
                                   "(version 1 is the model before"),
            std::string::npos)
      << s.message();

  s = fit::ReadModelFile(dir + "/none.json", &m);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), dir + "/none.json: cannot open");
}

TEST(FitCommandTest, BadOptionsAreErrors) {
  FitCommandOptions o;
  bool help = false;
  auto parse = [&](std::vector<const char*> argv) {
    return ParseFitOptions(int(argv.size()), argv.data(), &o, &help);
  };
  EXPECT_NE(parse({"fit"}).message().find("no results table"),
            std::string::npos);
  EXPECT_NE(parse({"fit", "r.csv", "--generate"}).message().find("give one"),
            std::string::npos);
  EXPECT_NE(parse({"fit", "--generate", "--frames", "0"})
                .message()
                .find("--frames 0"),
            std::string::npos);
  EXPECT_NE(parse({"fit", "--generate", "--bogus", "1"})
                .message()
                .find("unknown option --bogus"),
            std::string::npos);
  EXPECT_NE(parse({"fit", "r.csv", "--meshes", "a.ply"})
                .message()
                .find("need --generate"),
            std::string::npos);
  EXPECT_EQ(parse({"fit", "--generate", "--grid", "big"}).message(),
            "vpsim fit: --grid big: expected default or report");
  EXPECT_EQ(parse({"fit", "r.csv", "--prior-weight", "-1"}).message(),
            "vpsim fit: --prior-weight -1: expected a finite number >= 0");
  EXPECT_TRUE(parse({"fit", "--generate", "--grid", "report"}).ok());
  EXPECT_EQ(o.data.settings.size(), ReportFitSettings().size());
  EXPECT_TRUE(parse({"fit", "r.csv", "--split", "leave-one-chip-out"}).ok());
  EXPECT_EQ(o.fit.splits, std::vector<std::string>{"leave-one-chip-out"});

  RunOptions run;
  auto parse_run = [&](std::vector<const char*> argv) {
    return ParseRunOptions(int(argv.size()), argv.data(), &run, &help);
  };
  EXPECT_EQ(parse_run({"run", "--fidelity", "fitted"}).message(),
            "vpsim run: --fidelity fitted needs --model FILE");
  EXPECT_EQ(parse_run({"run", "--model", "fit.json"}).message(),
            "vpsim run: --model needs --fidelity fitted");
  EXPECT_EQ(
      parse_run({"run", "--fidelity", "fast"}).message(),
      "vpsim run: --fidelity fast: expected approximate, cycle or fitted");
}

}  // namespace
}  // namespace vpsim
