// Writing CSV (RFC 4180): a cell is quoted only when it needs it, that is
// when it holds a comma, a quote or a line break, and a quote inside it is
// doubled. The sweep's and the fit's results tables (sweep/results_table.h,
// fit/results_table.h) and the sweep's journal write their lines with it.
#ifndef VPSIM_CORE_CSV_H_
#define VPSIM_CORE_CSV_H_

#include <string>
#include <vector>

namespace vpsim {

std::string CsvCell(const std::string& cell);
// The cells joined by commas, without a line end.
std::string CsvLine(const std::vector<std::string>& cells);

}  // namespace vpsim

#endif  // VPSIM_CORE_CSV_H_
