// The sweep's results table: named columns, rows of text cells, written as
// CSV (RFC 4180 quoting where a cell needs it) and as JSON, and read back.
//
// Cells are text, exactly as written: numbers in shortest round-trip form
// (FormatNumber, sweep/spec.h), so a table read back and written again is
// the same bytes. An empty cell is "no value" (a statistic the point did not
// have, an axis that does not apply to it); JSON writes it as null, as it
// does non-finite numbers ("nan", "inf" in the CSV).
#ifndef VPSIM_SWEEP_RESULTS_TABLE_H_
#define VPSIM_SWEEP_RESULTS_TABLE_H_

#include <cstddef>
#include <string>
#include <vector>

#include "core/status.h"

namespace vpsim::sweep {

class ResultsTable {
 public:
  ResultsTable() = default;
  explicit ResultsTable(std::vector<std::string> columns);

  const std::vector<std::string>& columns() const { return columns_; }
  size_t row_count() const { return rows_.size(); }
  const std::vector<std::string>& row(size_t i) const { return rows_[i]; }
  // Appends a row; it must have one cell per column (a bug otherwise).
  void AddRow(std::vector<std::string> cells);

  // The column's position, or -1 when the table has no such column.
  int Column(const std::string& name) const;
  // The cell as text ("" for an absent column).
  std::string Text(size_t row, const std::string& column) const;
  // The cell as a number: false (and *value untouched) when the column is
  // absent, the cell empty or not a number.
  bool Number(size_t row, const std::string& column, double* value) const;
  // The cell as a number, NaN where Number would return false.
  double Value(size_t row, const std::string& column) const;

  std::string ToCsv() const;
  // {"columns": [...], "rows": [{"column": value, ...}, ...]}: the cells of
  // `text_columns` as JSON strings, every other cell as a JSON number (null
  // when empty or not finite).
  std::string ToJson(const std::vector<std::string>& text_columns) const;

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
};

// Parses CSV text (a header line, then rows with as many cells); errors name
// `path` and the line.
Status ParseResultsCsv(const std::string& text, const std::string& path,
                       ResultsTable* table);
Status ReadResultsCsv(const std::string& path, ResultsTable* table);

}  // namespace vpsim::sweep

#endif  // VPSIM_SWEEP_RESULTS_TABLE_H_
