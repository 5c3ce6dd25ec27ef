#include "sweep/sweep.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "core/csv.h"
#include "sweep/journal.h"

namespace vpsim::sweep {
namespace {

// What a rank sends rank 0: a status line ("ok", "stopped" or "error
// MESSAGE"), then per point "P REUSED BYTES\n" and its journal text.
std::string RankMessage(const Status& status, bool stopped,
                        const std::vector<PointResult>& points,
                        const std::string& hash) {
  std::string message = stopped       ? "stopped"
                        : status.ok() ? "ok"
                                      : "error " + status.message();
  for (char& c : message) {
    if (c == '\n') c = ' ';
  }
  std::string out = message + "\n";
  for (const PointResult& p : points) {
    const std::string text = SerializePoint(p, hash);
    out += std::to_string(p.index) + " " + (p.reused ? "1" : "0") + " " +
           std::to_string(text.size()) + "\n" + text;
  }
  return out;
}

Status ParseRankMessage(const std::string& text, int rank,
                        const std::string& hash, std::string* status,
                        std::vector<PointResult>* points) {
  const std::string where = "rank " + std::to_string(rank);
  size_t at = text.find('\n');
  if (at == std::string::npos)
    return Status::Error(where + ": a malformed message");
  *status = text.substr(0, at);
  ++at;
  while (at < text.size()) {
    const size_t eol = text.find('\n', at);
    if (eol == std::string::npos)
      return Status::Error(where + ": a malformed message");
    int index = 0, reused = 0;
    unsigned long long bytes = 0;
    if (std::sscanf(text.c_str() + at, "%d %d %llu", &index, &reused, &bytes) !=
            3 ||
        eol + 1 + bytes > text.size()) {
      return Status::Error(where + ": a malformed message");
    }
    PointResult p;
    if (Status s = ParsePoint(text.substr(eol + 1, bytes), where, hash, &p);
        !s.ok()) {
      return s;
    }
    p.reused = reused != 0;
    points->push_back(std::move(p));
    at = eol + 1 + bytes;
  }
  return Status::Ok();
}

std::string TimingsCsv(const std::vector<PointResult>& points) {
  std::string out =
      "point,key,rank,frames,simulator_seconds,wall_seconds,reused\n";
  for (const PointResult& p : points) {
    out += CsvLine({std::to_string(p.index), p.key, std::to_string(p.rank),
                    std::to_string(p.rows.size()),
                    FormatNumber(p.simulator_seconds),
                    FormatNumber(p.wall_seconds), p.reused ? "1" : "0"}) +
           "\n";
  }
  return out;
}

// This process's points: from the journal where finished, else run and
// journalled.
Status RunMyPoints(const Grid& grid, const SweepOptions& options,
                   const std::string& hash, int rank, int size,
                   std::vector<PointResult>* mine, bool* stopped) {
  int total = 0;
  for (size_t i = size_t(rank); i < grid.points.size(); i += size_t(size))
    ++total;
  int done = 0, run = 0;
  for (size_t i = size_t(rank); i < grid.points.size(); i += size_t(size)) {
    const Point& point = grid.points[i];
    PointResult result;
    bool reused = false;
    const std::string path =
        options.out_dir.empty()
            ? ""
            : PointJournalPath(options.out_dir, point.index);
    if (!path.empty()) {
      std::string text;
      if (Status s = ReadFileIfExists(path, &text, &reused); !s.ok()) return s;
      if (reused) {
        if (Status s = ParsePoint(text, path, hash, &result); !s.ok()) {
          return Status::Error(s.message() +
                               " (--restart runs the sweep afresh)");
        }
        if (result.index != point.index || result.key != point.key) {
          return Status::Error(
              path + ": journals point " + std::to_string(result.index) + " (" +
              result.key + "), expected " + std::to_string(point.index) + " (" +
              point.key + ")");
        }
        result.reused = true;
      }
    }
    if (!reused) {
      if (options.stop_after > 0 && run == options.stop_after) {
        *stopped = true;
        return Status::Ok();
      }
      if (Status s = RunPoint(point, rank, &result); !s.ok()) return s;
      if (!path.empty()) {
        if (Status s = WriteFileAtomically(path, SerializePoint(result, hash));
            !s.ok()) {
          return s;
        }
      }
      ++run;
    }
    ++done;
    mine->push_back(std::move(result));
    if (options.on_point) {
      options.on_point(
          PointEvent{point, mine->back(), reused, done, total, rank});
    }
  }
  return Status::Ok();
}

}  // namespace

const std::vector<std::string>& TextColumns() {
  static const std::vector<std::string> columns = {
      "key", "workload", "chip", "mode", "coherence", "cull", "fidelity"};
  return columns;
}

ResultsTable AssembleTable(const Grid& grid,
                           const std::vector<PointResult>& points) {
  std::vector<std::string> columns = {"point", "key"};
  columns.insert(columns.end(), AxisColumns().begin(), AxisColumns().end());
  std::map<std::string, size_t> position;
  for (const PointResult& p : points) {
    for (const std::string& c : p.columns) {
      if (position.emplace(c, columns.size()).second) columns.push_back(c);
    }
  }
  ResultsTable table(columns);
  for (const PointResult& p : points) {
    const Point& point = grid.points[size_t(p.index)];
    std::vector<size_t> where;
    for (const std::string& c : p.columns) where.push_back(position[c]);
    for (const auto& row : p.rows) {
      std::vector<std::string> cells(columns.size());
      cells[0] = std::to_string(point.index);
      cells[1] = point.key;
      for (size_t a = 0; a < point.axis_cells.size(); ++a)
        cells[2 + a] = point.axis_cells[a];
      for (size_t c = 0; c < row.size() && c < where.size(); ++c)
        cells[where[c]] = row[c];
      table.AddRow(std::move(cells));
    }
  }
  return table;
}

Status RunSweep(const Spec& spec, const SweepOptions& options,
                SweepResult* result) {
  SweepResult r;
  if (Status s = ExpandGrid(spec, &r.grid); !s.ok()) return s;
  r.spec_hash = CanonicalHash(CanonicalText(spec));
  const bool mpi = options.mpi != nullptr && options.mpi->active();
  const int rank = mpi ? options.mpi->rank() : 0;
  const int size = mpi ? options.mpi->size() : 1;

  // Rank 0 prepares the folder; the others wait for its verdict.
  if (!options.out_dir.empty()) {
    std::string verdict;
    if (rank == 0) {
      const Status s =
          PrepareJournal(options.out_dir, CanonicalText(spec), options.restart);
      verdict = s.ok() ? "ok" : s.message();
    }
    if (mpi) verdict = options.mpi->Broadcast(verdict);
    if (verdict != "ok") return Status::Error(verdict);
  }

  std::vector<PointResult> mine;
  bool stopped = false;
  const Status mine_status =
      RunMyPoints(r.grid, options, r.spec_hash, rank, size, &mine, &stopped);

  std::vector<std::string> messages;
  if (mpi) {
    messages = options.mpi->Gather(
        RankMessage(mine_status, stopped, mine, r.spec_hash));
  }
  if (rank != 0) {
    for (const PointResult& p : mine)
      (p.reused ? r.points_reused : r.points_run)++;
    r.stopped = stopped;
    *result = std::move(r);
    return mine_status;
  }
  std::vector<PointResult> all;
  Status first_error = mine_status;
  if (mpi) {
    for (size_t k = 0; k < messages.size(); ++k) {
      std::string status;
      std::vector<PointResult> points;
      if (Status s = ParseRankMessage(messages[k], int(k), r.spec_hash, &status,
                                      &points);
          !s.ok()) {
        return s;
      }
      if (status == "stopped") stopped = true;
      if (status.starts_with("error ") && first_error.ok()) {
        first_error = Status::Error("rank " + std::to_string(k) + ": " +
                                    status.substr(6));
      }
      for (PointResult& p : points) all.push_back(std::move(p));
    }
  } else {
    all = std::move(mine);
  }
  for (const PointResult& p : all)
    (p.reused ? r.points_reused : r.points_run)++;
  if (!first_error.ok()) return first_error;
  r.stopped = stopped;
  std::sort(all.begin(), all.end(),
            [](const PointResult& a, const PointResult& b) {
              return a.index < b.index;
            });
  if (!stopped) {
    if (all.size() != r.grid.points.size()) {
      return Status::Error("the ranks returned " + std::to_string(all.size()) +
                           " of " + std::to_string(r.grid.points.size()) +
                           " points");
    }
    for (size_t i = 0; i < all.size(); ++i) {
      if (all[i].index != int(i)) {
        return Status::Error(
            "point " + std::to_string(i) + " came back " +
            (all[i].index < int(i) ? "twice" : "from no rank"));
      }
    }
    r.table = AssembleTable(r.grid, all);
    if (!options.out_dir.empty()) {
      const std::string& dir = options.out_dir;
      if (Status s = WriteFileAtomically(dir + "/results.csv", r.table.ToCsv());
          !s.ok()) {
        return s;
      }
      if (Status s = WriteFileAtomically(dir + "/results.json",
                                         r.table.ToJson(TextColumns()));
          !s.ok()) {
        return s;
      }
      if (Status s = WriteFileAtomically(dir + "/timings.csv", TimingsCsv(all));
          !s.ok()) {
        return s;
      }
    }
  }
  r.points = std::move(all);
  *result = std::move(r);
  return Status::Ok();
}

}  // namespace vpsim::sweep
