// A sweep results table (issue 7): one row per (point, frame), CSV with a
// header. Columns are the run's statistics by "group.name" (as in
// FrameResult::all_stats: timing.frame_cycles, bus.total_bytes, ...) and the
// sweep's axis columns (point, workload, chip, mode, tolerance_px,
// colour_bits, coherence, lights, cull, fidelity, frame). `vpsim sweep`
// writes such a table; `vpsim fit --generate` writes one of its own
// (tools/fit_command.h).
//
// Cells are kept as text and parsed when a column is asked for as numbers,
// so a table may carry columns the reader does not know; a cell that is not a
// number where a number is needed is an error naming the file, the line and
// the column.
#ifndef VPSIM_FIT_RESULTS_TABLE_H_
#define VPSIM_FIT_RESULTS_TABLE_H_

#include <cstddef>
#include <string>
#include <vector>

#include "core/status.h"

namespace vpsim::fit {

class ResultsTable {
 public:
  ResultsTable() = default;
  // An empty table with these columns; `source` names it in errors.
  ResultsTable(std::vector<std::string> columns, std::string source);

  const std::string& source() const { return source_; }
  const std::vector<std::string>& columns() const { return columns_; }
  size_t row_count() const { return rows_.size(); }
  // -1 when there is no such column.
  int ColumnIndex(const std::string& name) const;
  bool HasColumn(const std::string& name) const {
    return ColumnIndex(name) >= 0;
  }
  const std::string& Cell(size_t row, int column) const {
    return rows_[row][size_t(column)];
  }
  // Line of the row in the source (1 is the header), for errors.
  size_t Line(size_t row) const { return lines_[row]; }

  // One row, a cell per column (CHECKed); line 0: the next line.
  void AddRow(std::vector<std::string> cells, size_t line = 0);
  // A subset of the rows, in the given order, keeping their lines.
  ResultsTable Select(const std::vector<size_t>& rows) const;

  // The column's cells as finite doubles. A missing column: "FILE: no column
  // NAME"; a bad cell: "FILE:LINE: column NAME: 'x' is not a number".
  Status Numbers(const std::string& column, std::vector<double>* values) const;
  // The column's cells as text ("FILE: no column NAME" when missing).
  Status Texts(const std::string& column,
               std::vector<std::string>* values) const;
  // One cell as a finite double, same errors as Numbers.
  Status Number(size_t row, const std::string& column, double* value) const;

 private:
  std::string source_;
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<size_t> lines_;
};

// RFC 4180 CSV: a header line, then rows of as many cells; a cell may be
// quoted ("a,b", "" for a quote). An empty line ends nothing and is skipped.
// Errors name source and line: a row with the wrong number of cells, an
// unterminated quote, a duplicate or empty column name, no header.
Status ParseResultsCsv(const std::string& text, const std::string& source,
                       ResultsTable* table);
Status ReadResultsCsv(const std::string& path, ResultsTable* table);
// Quotes only the cells that need it. Doubles are written by the caller
// (the generator writes shortest round-trip text).
std::string ResultsCsvText(const ResultsTable& table);
Status WriteResultsCsv(const ResultsTable& table, const std::string& path);

}  // namespace vpsim::fit

#endif  // VPSIM_FIT_RESULTS_TABLE_H_
