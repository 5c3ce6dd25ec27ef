// report.json beside index.html: the same Document for programs (and the
// ctest check that the page's tables hold numbers). A cell is a number when
// measured, {"paper": number} when it is the paper's, a string when it is a
// label and {"unavailable": why} when not measured.
#ifndef VPSIM_REPORT_JSON_EXPORT_H_
#define VPSIM_REPORT_JSON_EXPORT_H_

#include <ostream>

#include "report/document.h"

namespace vpsim::report {

void WriteJson(const Document& document, double seconds, std::ostream& out);

}  // namespace vpsim::report

#endif  // VPSIM_REPORT_JSON_EXPORT_H_
