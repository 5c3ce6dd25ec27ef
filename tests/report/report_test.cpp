// `vpsim report --small`, in process as main.cpp runs it: the page and
// report.json exist, every built section's tables hold measured numbers,
// the paper's numbers are marked as the paper's, and bad options are errors
// naming the option.
#include "report/report_command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <unistd.h>

namespace vpsim::report {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The <table id="..."> ... </table> blocks of the page, by id. Found with
// string search, not std::regex: libstdc++'s regex executor recurses once
// per character of a lazy [\s\S]*? and overflows the stack on a large table
// (seen under ASan, whose frames are bigger).
std::vector<std::pair<std::string, std::string>> Tables(const std::string& html) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::string open = "<table id=\"", close = "</table>";
  for (size_t at = html.find(open); at != std::string::npos; at = html.find(open, at)) {
    const size_t id_begin = at + open.size();
    const size_t id_end = html.find("\">", id_begin);
    const size_t end = id_end == std::string::npos ? id_end : html.find(close, id_end);
    if (end == std::string::npos) break;  // malformed: the checks below fail
    out.emplace_back(html.substr(id_begin, id_end - id_begin),
                     html.substr(id_end + 2, end - (id_end + 2)));
    at = end + close.size();
  }
  return out;
}

// Cells written as measured numbers: <td>NUMBER</td> (no class).
int MeasuredNumbers(const std::string& table_html) {
  const std::regex cell(R"re(<td>([-+0-9.eE]+)</td>)re");
  int n = 0;
  for (std::sregex_iterator i(table_html.begin(), table_html.end(), cell), end; i != end; ++i) {
    if (std::isfinite(std::strtod((*i)[1].str().c_str(), nullptr))) ++n;
  }
  return n;
}

class ReportSmall : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Per process: ctest runs each test of the suite in its own, in parallel.
    dir_ = new std::string(testing::TempDir() + "/vpsim_report_small_" +
                           std::to_string(getpid()));
    std::filesystem::remove_all(*dir_);
    const char* argv[] = {"report", "--small", "--quiet", "--out", dir_->c_str()};
    ReportOptions options;
    bool help = false;
    status_ = new Status(ParseReportOptions(5, argv, &options, &help));
    if (status_->ok()) *status_ = Report(options, &result_);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete status_;
  }
  // One report run for all the checks (each test is a process under ctest,
  // and the run is the slow part, 12 s under ASan).
  static void WritesThePageAndTheJson();
  static void EveryTableHasMeasuredNumbers();
  static void TableOneHasTheMeasuredErrorsAndThePapersColumn();
  static void PicturesThePageLinksExist();
  static void SectionsNotBuiltSaySo();
  static void FidelityLevelsUseTheReportsFit();
  static std::string* dir_;
  static Status* status_;
  static ReportResult result_;
};
std::string* ReportSmall::dir_ = nullptr;
Status* ReportSmall::status_ = nullptr;
ReportResult ReportSmall::result_;

void ReportSmall::WritesThePageAndTheJson() {
  ASSERT_TRUE(status_->ok()) << status_->message();
  EXPECT_EQ(result_.index_html, *dir_ + "/index.html");
  const std::string html = ReadFile(result_.index_html);
  EXPECT_NE(html.find("<!DOCTYPE html>"), std::string::npos);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  // Self-contained: inline style, no external script or stylesheet.
  EXPECT_NE(html.find("<style>"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  const std::string json = ReadFile(result_.report_json);
  EXPECT_NE(json.find("\"sections\""), std::string::npos);
  EXPECT_NE(json.find("\"table1_stanford_bunny_bun_zipper_res3\""), std::string::npos);
}

void ReportSmall::EveryTableHasMeasuredNumbers() {
  ASSERT_TRUE(status_->ok()) << status_->message();
  const std::string html = ReadFile(result_.index_html);
  const auto tables = Tables(html);
  std::vector<std::string> ids;
  for (const auto& [id, body] : tables) {
    ids.push_back(id);
    if (id.ends_with("_paper")) {
      // The paper's tables: only the paper's numbers, each marked.
      EXPECT_EQ(MeasuredNumbers(body), 0) << id;
      EXPECT_NE(body.find("class=\"paper\""), std::string::npos) << id;
      continue;
    }
    EXPECT_GT(MeasuredNumbers(body), 3) << id;
  }
  for (const char* want : {"table1_stanford_bunny_bun_zipper_res3", "table2_vpsim",
                           "table2_paper", "table3_vpsim", "table3_paper", "figure8", "figure9",
                           "bus_stanford_bunny_bun_zipper_res3", "fit_parameters",
                           "fit_held_out", "fidelity_levels", "runs"}) {
    EXPECT_NE(std::find(ids.begin(), ids.end(), want), ids.end()) << want;
  }
}

void ReportSmall::TableOneHasTheMeasuredErrorsAndThePapersColumn() {
  ASSERT_TRUE(status_->ok()) << status_->message();
  const Measurements& m = result_.measurements;
  ASSERT_EQ(m.meshes.size(), 1u);
  const RunResult& fixed = m.meshes[0].fixed.result;
  ASSERT_EQ(fixed.frames.size(), 2u);
  for (const FrameResult& f : fixed.frames) {
    EXPECT_EQ(f.error.over_tolerance, 0u);
    EXPECT_GT(f.error.object_rms, 0);
    if (!f.image_error.available) GTEST_SKIP() << f.image_error.unavailable_reason;
    EXPECT_GT(f.image_error.covered_pixels, 0u);
  }
  const std::string html = ReadFile(result_.index_html);
  // The paper's Bunny column: its speed-up 4.25 and image e_rms 8.5e-3,
  // marked as the paper's.
  EXPECT_NE(html.find("<td class=\"paper\">4.25</td>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"paper\">0.0085</td>"), std::string::npos);
}

void ReportSmall::PicturesThePageLinksExist() {
  ASSERT_TRUE(status_->ok()) << status_->message();
  const std::string html = ReadFile(result_.index_html);
  const std::regex img(R"re(<img src="([^"]+)")re");
  int n = 0;
  for (std::sregex_iterator i(html.begin(), html.end(), img), end; i != end; ++i, ++n) {
    const std::string path = *dir_ + "/" + (*i)[1].str();
    EXPECT_TRUE(std::filesystem::exists(path)) << path;
    EXPECT_GT(std::filesystem::file_size(path), 54u) << path;
  }
  const FrameResult& f = result_.measurements.meshes[0].fixed.result.frames[1];
  if (f.image_error.available) {
    EXPECT_GE(n, 3);
  }
}

void ReportSmall::SectionsNotBuiltSaySo() {
  ASSERT_TRUE(status_->ok()) << status_->message();
  const std::string json = ReadFile(result_.report_json);
  // Either built, or not built with the reason; never an empty section
  // passed off as built.
  auto count = [&](const std::regex& r) {
    return std::distance(std::sregex_iterator(json.begin(), json.end(), r),
                         std::sregex_iterator());
  };
  const std::regex not_built(R"re("built":false,"not_built":"[^"]+")re");
  const std::regex any_not_built(R"re("built":false)re");
  const std::regex built(R"re("built":true)re");
  EXPECT_GE(count(built), 6);
  EXPECT_EQ(count(any_not_built), count(not_built));
}

void ReportSmall::FidelityLevelsUseTheReportsFit() {
  ASSERT_TRUE(status_->ok()) << status_->message();
  const Measurements& m = result_.measurements;
  ASSERT_TRUE(m.fit.status.ok()) << m.fit.status.message();
  const FidelityRuns& f = m.fidelity;
  ASSERT_TRUE(f.status.ok()) << f.status.message();
  // The fitted level read the model the report wrote beside the page.
  EXPECT_EQ(f.model_path, *dir_ + "/fit.json");
  EXPECT_TRUE(std::filesystem::exists(f.model_path));
  ASSERT_EQ(f.points.size(), 3 * m.settings.fidelity_tolerances.size());
  for (const FidelityLevelPoint& p : f.points) {
    SCOPED_TRACE(p.level + " at " + std::to_string(p.tolerance_px));
    EXPECT_GT(p.seconds_per_frame, 0);
    if (p.level == "cycle") {
      EXPECT_EQ(p.cycle_error_pct, 0);
    }
    if (p.level == "fitted") {
      EXPECT_TRUE(std::isnan(p.max_screen_error_px));
    } else {
      EXPECT_LE(p.max_screen_error_px, p.tolerance_px);
    }
    EXPECT_TRUE(std::isfinite(p.cycle_error_pct));
  }
}

TEST_F(ReportSmall, PageTablesPicturesAndSections) {
  {
    SCOPED_TRACE("WritesThePageAndTheJson");
    WritesThePageAndTheJson();
  }
  {
    SCOPED_TRACE("EveryTableHasMeasuredNumbers");
    EveryTableHasMeasuredNumbers();
  }
  {
    SCOPED_TRACE("TableOneHasTheMeasuredErrorsAndThePapersColumn");
    TableOneHasTheMeasuredErrorsAndThePapersColumn();
  }
  {
    SCOPED_TRACE("PicturesThePageLinksExist");
    PicturesThePageLinksExist();
  }
  {
    SCOPED_TRACE("SectionsNotBuiltSaySo");
    SectionsNotBuiltSaySo();
  }
  {
    SCOPED_TRACE("FidelityLevelsUseTheReportsFit");
    FidelityLevelsUseTheReportsFit();
  }
}

TEST(ReportOptionsTest, BadOptionsAreErrorsNamingThem) {
  ReportOptions o;
  bool help = false;
  const char* unknown[] = {"report", "--colour"};
  Status s = ParseReportOptions(2, unknown, &o, &help);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--colour"), std::string::npos) << s.message();
  const char* frames[] = {"report", "--frames", "0"};
  s = ParseReportOptions(3, frames, &o, &help);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--frames 0"), std::string::npos) << s.message();
  const char* empty[] = {"report", "--meshes", "a.ply,,b.ply"};
  s = ParseReportOptions(3, empty, &o, &help);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--meshes"), std::string::npos) << s.message();
  const char* missing[] = {"report", "--out"};
  s = ParseReportOptions(2, missing, &o, &help);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--out"), std::string::npos) << s.message();
}

TEST(ReportOptionsTest, AMeshThatDoesNotLoadIsAnErrorNamingIt) {
  ReportOptions o;
  o.small = true;
  o.quiet = true;
  o.meshes = {"/nonexistent/mesh.ply"};
  o.out_dir = testing::TempDir() + "/vpsim_report_bad_mesh_" + std::to_string(getpid());
  ReportResult r;
  const Status s = Report(o, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/nonexistent/mesh.ply"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace vpsim::report
