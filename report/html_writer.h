// index.html from a Document: one self-contained page (inline CSS, inline
// SVG figures, pictures by relative path). The paper's numbers are set apart
// (class "paper", italic, marked "paper") so that nobody takes them for ours.
#ifndef VPSIM_REPORT_HTML_WRITER_H_
#define VPSIM_REPORT_HTML_WRITER_H_

#include <string>

#include "report/document.h"

namespace vpsim::report {

std::string EscapeHtml(const std::string& text);
// %.*g with `digits` significant digits; non-finite as "n/a".
std::string FormatNumber(double v, int digits);
std::string RenderHtml(const Document& document);

}  // namespace vpsim::report

#endif  // VPSIM_REPORT_HTML_WRITER_H_
