#include "sweep/results_table.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "core/check.h"
#include "core/csv.h"
#include "tools/json_writer.h"

namespace vpsim::sweep {
namespace {

bool ParseNumber(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0' || errno == ERANGE) return false;
  *value = v;
  return true;
}

}  // namespace

ResultsTable::ResultsTable(std::vector<std::string> columns)
    : columns_(std::move(columns)) {}

void ResultsTable::AddRow(std::vector<std::string> cells) {
  VPSIM_CHECK(cells.size() == columns_.size());
  rows_.push_back(std::move(cells));
}

int ResultsTable::Column(const std::string& name) const {
  const auto it = std::find(columns_.begin(), columns_.end(), name);
  return it == columns_.end() ? -1 : int(it - columns_.begin());
}

std::string ResultsTable::Text(size_t row, const std::string& column) const {
  const int c = Column(column);
  return c < 0 ? std::string() : rows_[row][size_t(c)];
}

bool ResultsTable::Number(size_t row, const std::string& column,
                          double* value) const {
  const int c = Column(column);
  if (c < 0) return false;
  return ParseNumber(rows_[row][size_t(c)], value);
}

double ResultsTable::Value(size_t row, const std::string& column) const {
  double v = std::numeric_limits<double>::quiet_NaN();
  Number(row, column, &v);
  return v;
}

std::string ResultsTable::ToCsv() const {
  std::string out = CsvLine(columns_) + "\n";
  for (const auto& r : rows_) out += CsvLine(r) + "\n";
  return out;
}

std::string ResultsTable::ToJson(
    const std::vector<std::string>& text_columns) const {
  std::vector<bool> is_text(columns_.size());
  for (size_t c = 0; c < columns_.size(); ++c) {
    is_text[c] = std::find(text_columns.begin(), text_columns.end(),
                           columns_[c]) != text_columns.end();
  }
  std::ostringstream out;
  {
    JsonWriter json(out);
    json.BeginObject();
    json.Key("columns");
    json.BeginArray();
    for (const std::string& c : columns_) json.Value(c);
    json.EndArray();
    json.Key("rows");
    json.BeginArray();
    for (const auto& r : rows_) {
      json.BeginObject();
      for (size_t c = 0; c < columns_.size(); ++c) {
        json.Key(columns_[c]);
        double v = 0;
        if (is_text[c]) {
          json.Value(r[c]);
        } else if (ParseNumber(r[c], &v)) {
          json.Value(v);  // NaN and infinity as null
        } else {
          json.Value(std::numeric_limits<double>::quiet_NaN());
        }
      }
      json.EndObject();
    }
    json.EndArray();
    json.EndObject();
  }
  return out.str();
}

Status ParseResultsCsv(const std::string& text, const std::string& path,
                       ResultsTable* table) {
  std::vector<std::vector<std::string>> lines;
  std::vector<int> line_numbers;
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false, in_cell = false;
  int line = 1, start_line = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          cell += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        if (ch == '\n') ++line;
        cell += ch;
      }
      continue;
    }
    if (ch == '"') {
      if (!cell.empty()) {
        return Status::Error(path + ":" + std::to_string(line) +
                             ": a quote inside an unquoted cell");
      }
      quoted = true;
      in_cell = true;
    } else if (ch == ',') {
      cells.push_back(std::move(cell));
      cell.clear();
      in_cell = true;
    } else if (ch == '\n') {
      cells.push_back(std::move(cell));
      cell.clear();
      lines.push_back(std::move(cells));
      line_numbers.push_back(start_line);
      cells.clear();
      in_cell = false;
      start_line = ++line;
    } else if (ch != '\r') {
      cell += ch;
      in_cell = true;
    }
  }
  if (quoted) {
    return Status::Error(path + ":" + std::to_string(start_line) +
                         ": unterminated quoted cell");
  }
  if (in_cell || !cell.empty()) {
    cells.push_back(std::move(cell));
    lines.push_back(std::move(cells));
    line_numbers.push_back(start_line);
  }
  if (lines.empty())
    return Status::Error(path + ": empty results table (no header line)");
  ResultsTable t(lines[0]);
  for (size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].size() != lines[0].size()) {
      return Status::Error(path + ":" + std::to_string(line_numbers[i]) + ": " +
                           std::to_string(lines[i].size()) +
                           " cells, the header has " +
                           std::to_string(lines[0].size()));
    }
    t.AddRow(std::move(lines[i]));
  }
  *table = std::move(t);
  return Status::Ok();
}

Status ReadResultsCsv(const std::string& path, ResultsTable* table) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return Status::Error(
        path + ": cannot read results table: " + std::strerror(errno));
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  return ParseResultsCsv(text, path, table);
}

}  // namespace vpsim::sweep
