#include "fit/results_table.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

#include "core/check.h"
#include "core/csv.h"

namespace vpsim::fit {
namespace {

// Splits one record starting at text[*pos]; advances past its line end.
// *lines_used counts the newlines consumed (a quoted cell may hold some).
bool SplitRecord(const std::string& text, size_t* pos,
                 std::vector<std::string>* cells, size_t* lines_used,
                 std::string* error) {
  cells->clear();
  *lines_used = 1;
  std::string cell;
  bool quoted = false, was_quoted = false;
  size_t i = *pos;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          cell += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        if (c == '\n') ++*lines_used;
        cell += c;
      }
      continue;
    }
    if (c == '"' && cell.empty() && !was_quoted) {
      quoted = was_quoted = true;
    } else if (c == ',') {
      cells->push_back(std::move(cell));
      cell.clear();
      was_quoted = false;
    } else if (c == '\n') {
      break;
    } else if (c != '\r') {
      if (was_quoted) {
        *error = "text after a closing quote";
        return false;
      }
      cell += c;
    }
  }
  if (quoted) {
    *error = "unterminated quote";
    return false;
  }
  cells->push_back(std::move(cell));
  *pos = i < text.size() ? i + 1 : i;
  return true;
}

bool ParseDouble(const std::string& text, double* value) {
  if (text.empty()) return false;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (*begin == '+') ++begin;
  const auto r = std::from_chars(begin, end, *value);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(*value);
}

}  // namespace

ResultsTable::ResultsTable(std::vector<std::string> columns, std::string source)
    : source_(std::move(source)), columns_(std::move(columns)) {}

int ResultsTable::ColumnIndex(const std::string& name) const {
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i] == name) return int(i);
  }
  return -1;
}

void ResultsTable::AddRow(std::vector<std::string> cells, size_t line) {
  VPSIM_CHECK(cells.size() == columns_.size());
  lines_.push_back(line != 0 ? line : rows_.size() + 2);
  rows_.push_back(std::move(cells));
}

ResultsTable ResultsTable::Select(const std::vector<size_t>& rows) const {
  ResultsTable out(columns_, source_);
  for (size_t r : rows) out.AddRow(rows_[r], lines_[r]);
  return out;
}

Status ResultsTable::Number(size_t row, const std::string& column,
                            double* value) const {
  const int c = ColumnIndex(column);
  if (c < 0) return Status::Error(source_ + ": no column " + column);
  if (!ParseDouble(rows_[row][size_t(c)], value)) {
    return Status::Error(source_ + ":" + std::to_string(lines_[row]) +
                         ": column " + column + ": '" + rows_[row][size_t(c)] +
                         "' is not a number");
  }
  return Status::Ok();
}

Status ResultsTable::Numbers(const std::string& column,
                             std::vector<double>* values) const {
  if (!HasColumn(column))
    return Status::Error(source_ + ": no column " + column);
  values->assign(rows_.size(), 0.0);
  for (size_t r = 0; r < rows_.size(); ++r) {
    if (Status s = Number(r, column, &(*values)[r]); !s.ok()) return s;
  }
  return Status::Ok();
}

Status ResultsTable::Texts(const std::string& column,
                           std::vector<std::string>* values) const {
  const int c = ColumnIndex(column);
  if (c < 0) return Status::Error(source_ + ": no column " + column);
  values->clear();
  for (const auto& row : rows_) values->push_back(row[size_t(c)]);
  return Status::Ok();
}

Status ParseResultsCsv(const std::string& text, const std::string& source,
                       ResultsTable* table) {
  size_t pos = 0, line = 1;
  std::vector<std::string> cells;
  std::string error;
  size_t used = 0;
  // The header: the first non-empty line.
  while (pos < text.size() && (text[pos] == '\n' || text[pos] == '\r')) {
    if (text[pos] == '\n') ++line;
    ++pos;
  }
  if (pos >= text.size())
    return Status::Error(source + ": empty file, expected a header line");
  if (!SplitRecord(text, &pos, &cells, &used, &error)) {
    return Status::Error(source + ":" + std::to_string(line) + ": " + error);
  }
  std::set<std::string> seen;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (cells[i].empty()) {
      return Status::Error(source + ":" + std::to_string(line) + ": column " +
                           std::to_string(i + 1) + " has no name");
    }
    if (!seen.insert(cells[i]).second) {
      return Status::Error(source + ":" + std::to_string(line) +
                           ": duplicate column " + cells[i]);
    }
  }
  ResultsTable out(cells, source);
  line += used;
  while (pos < text.size()) {
    const size_t start_line = line;
    if (text[pos] == '\n' || text[pos] == '\r') {
      if (text[pos] == '\n') ++line;
      ++pos;
      continue;
    }
    if (!SplitRecord(text, &pos, &cells, &used, &error)) {
      return Status::Error(source + ":" + std::to_string(start_line) + ": " +
                           error);
    }
    line += used;
    if (cells.size() != out.columns().size()) {
      return Status::Error(source + ":" + std::to_string(start_line) + ": " +
                           std::to_string(cells.size()) +
                           " cells, the header has " +
                           std::to_string(out.columns().size()));
    }
    out.AddRow(cells, start_line);
  }
  *table = std::move(out);
  return Status::Ok();
}

Status ReadResultsCsv(const std::string& path, ResultsTable* table) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseResultsCsv(text.str(), path, table);
}

std::string ResultsCsvText(const ResultsTable& table) {
  std::string out;
  for (size_t i = 0; i < table.columns().size(); ++i) {
    if (i > 0) out += ',';
    out += CsvCell(table.columns()[i]);
  }
  out += '\n';
  for (size_t r = 0; r < table.row_count(); ++r) {
    for (size_t i = 0; i < table.columns().size(); ++i) {
      if (i > 0) out += ',';
      out += CsvCell(table.Cell(r, int(i)));
    }
    out += '\n';
  }
  return out;
}

Status WriteResultsCsv(const ResultsTable& table, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return Status::Error(path + ": cannot write");
  out << ResultsCsvText(table);
  if (!out) return Status::Error(path + ": write failed");
  return Status::Ok();
}

}  // namespace vpsim::fit
