// The report page's sections, one function each, from the runs of
// report/measurements.h (and, for the paper's columns, report/paper_numbers.h).
// A section that cannot be built says so in Section::not_built.
#ifndef VPSIM_REPORT_SECTIONS_H_
#define VPSIM_REPORT_SECTIONS_H_

#include <string>

#include "report/document.h"
#include "report/measurements.h"

namespace vpsim::report {

// Table 1 per mesh: float32 vs variable-precision modelled T&L cycles
// (transform, lighting, other stages, frame total), speed-up, object-space
// RMS and max error, image-space e_rms; beside the paper's column for the
// same model where the paper has one.
Section Table1Section(const Measurements& m);
// Tables 2 and 3: bits operated on and equivalent 32-bit operations per
// coordinate for conventional, spatial and spatio-temporal transformation at
// output precisions 32, 16, 8, 4.
Section CoherenceTablesSection(const Measurements& m);
// Figure 8: modelled speed-up against the number of lights, 1..8.
Section Figure8Section(const Measurements& m);
// Figure 9: histogram of bits per vertex (driver.vertices_at_N_bits).
Section Figure9Section(const Measurements& m);
// The image-space error's pictures of one frame per mesh: chip, reference
// and their difference (files the Table 1 runs wrote).
Section ImageErrorPicturesSection(const Measurements& m);
// Bus bytes per frame by category, float32 vs variable precision.
Section BusBytesSection(const Measurements& m);
// Fitted throughput models and their held-out error (the fit module).
Section FittedModelsSection(const Measurements& m);
// The fidelity levels side by side: run time per frame and frame-cycle
// error against the cycle level, with the fitted model as a level.
Section FidelityLevelsSection(const Measurements& m);
// Pictures of the bits per vertex (the viz module).
Section PicturesSection(const Measurements& m, const std::string& out_dir);
// What was run, with which options, and how long each run took.
Section RunsSection(const Measurements& m, const std::string& command_line);

}  // namespace vpsim::report

#endif  // VPSIM_REPORT_SECTIONS_H_
