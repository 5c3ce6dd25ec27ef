#include "sweep/point_result.h"

#include <chrono>
#include <cstdlib>
#include <sstream>

#include "core/csv.h"
#include "sweep/results_table.h"

namespace vpsim::sweep {
namespace {

constexpr const char* kMagic = "vpsim-sweep-point 1";

// "name value" on one line; false when the line is not that.
bool Field(std::istream& in, const std::string& name, std::string* value) {
  std::string line;
  if (!std::getline(in, line) || !line.starts_with(name + " ")) return false;
  *value = line.substr(name.size() + 1);
  return true;
}

}  // namespace

const std::vector<std::string>& WorkloadColumns() {
  static const std::vector<std::string> columns = {"workload_vertices",
                                                   "workload_triangles"};
  return columns;
}

const std::vector<std::string>& ErrorColumns() {
  static const std::vector<std::string> columns = {
      "max_error_px",      "rms_error_px", "violations",
      "object_rms",        "object_max",   "max_colour_lsb",
      "colour_violations", "kept_bits",    "limit_bits"};
  return columns;
}

Status RunPoint(const Point& point, int rank, PointResult* result) {
  RunResult run;
  const auto start = std::chrono::steady_clock::now();
  const Status s = Run(point.options, &run);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (!s.ok()) {
    return Status::Error("point " + std::to_string(point.index) + " (" +
                         point.key + "): " + s.message());
  }
  PointResult r;
  r.index = point.index;
  r.key = point.key;
  r.rank = rank;
  r.wall_seconds = wall;
  r.columns = {"frame"};
  r.columns.insert(r.columns.end(), WorkloadColumns().begin(),
                   WorkloadColumns().end());
  r.columns.insert(r.columns.end(), ErrorColumns().begin(),
                   ErrorColumns().end());
  const size_t fixed = r.columns.size();
  if (!run.frames.empty()) {
    for (const auto& [name, value] : run.frames.front().all_stats)
      r.columns.push_back(name);
  }
  for (const FrameResult& f : run.frames) {
    r.simulator_seconds += f.simulator_seconds;
    // Every frame of one run lists the same statistics in the same order.
    if (fixed + f.all_stats.size() != r.columns.size()) {
      return Status::Error(
          "point " + std::to_string(point.index) + " (" + point.key +
          "): frame " + std::to_string(f.frame) + " has " +
          std::to_string(f.all_stats.size()) +
          " statistics, the first frame had a different count");
    }
    std::vector<std::string> row = {
        FormatNumber(f.frame),
        FormatNumber(double(run.vertices)),
        FormatNumber(double(run.triangles)),
        FormatNumber(f.error.max_px),
        FormatNumber(f.error.rms_px),
        FormatNumber(double(f.error.over_tolerance)),
        FormatNumber(f.error.object_rms),
        FormatNumber(f.error.object_max),
        FormatNumber(f.max_colour_lsb),
        FormatNumber(double(f.colour_violations)),
        FormatNumber(f.kept_bits),
        FormatNumber(f.limit_bits)};
    for (const auto& [name, value] : f.all_stats)
      row.push_back(FormatNumber(value));
    r.rows.push_back(std::move(row));
  }
  *result = std::move(r);
  return Status::Ok();
}

std::string SerializePoint(const PointResult& result,
                           const std::string& spec_hash) {
  std::string out = std::string(kMagic) + "\n";
  out += "index " + std::to_string(result.index) + "\n";
  out += "key " + result.key + "\n";
  out += "spec " + spec_hash + "\n";
  out += "rank " + std::to_string(result.rank) + "\n";
  out += "simulator_seconds " + FormatNumber(result.simulator_seconds) + "\n";
  out += "wall_seconds " + FormatNumber(result.wall_seconds) + "\n";
  out += "rows " + std::to_string(result.rows.size()) + "\n";
  out += CsvLine(result.columns) + "\n";
  for (const auto& row : result.rows) out += CsvLine(row) + "\n";
  out += "end\n";
  return out;
}

Status ParsePoint(const std::string& text, const std::string& where,
                  const std::string& spec_hash, PointResult* result) {
  std::istringstream in(text);
  std::string line, index, key, hash, rank, sim, wall, rows;
  if (!std::getline(in, line) || line != kMagic) {
    return Status::Error(where + ": not a sweep point journal (expected '" +
                         std::string(kMagic) + "' first)");
  }
  if (!Field(in, "index", &index) || !Field(in, "key", &key) ||
      !Field(in, "spec", &hash) || !Field(in, "rank", &rank) ||
      !Field(in, "simulator_seconds", &sim) ||
      !Field(in, "wall_seconds", &wall) || !Field(in, "rows", &rows)) {
    return Status::Error(where + ": a malformed point journal header");
  }
  if (hash != spec_hash) {
    return Status::Error(where + ": journalled for spec " + hash +
                         ", this spec is " + spec_hash);
  }
  if (!text.ends_with("\nend\n")) {
    return Status::Error(where +
                         ": incomplete point journal (no closing 'end' line)");
  }
  const size_t table_start = size_t(in.tellg());
  const std::string table =
      text.substr(table_start, text.size() - 4 - table_start);
  ResultsTable t;
  if (Status s = ParseResultsCsv(table, where, &t); !s.ok()) return s;
  char* end = nullptr;
  const long n = std::strtol(rows.c_str(), &end, 10);
  if (*end != '\0' || n < 0 || size_t(n) != t.row_count()) {
    return Status::Error(where + ": says " + rows + " rows, has " +
                         std::to_string(t.row_count()));
  }
  PointResult r;
  r.index = std::atoi(index.c_str());
  r.key = key;
  r.rank = std::atoi(rank.c_str());
  r.simulator_seconds = std::strtod(sim.c_str(), nullptr);
  r.wall_seconds = std::strtod(wall.c_str(), nullptr);
  r.columns = t.columns();
  for (size_t i = 0; i < t.row_count(); ++i) r.rows.push_back(t.row(i));
  *result = std::move(r);
  return Status::Ok();
}

}  // namespace vpsim::sweep
