// The paper's own numbers (Hao and Varshney, "Variable-Precision Rendering",
// I3D 2001, §8: Tables 1-3 and the text on Figure 9), typed in from
// /work/shared/paper/variable-precision-rendering.txt. These are the only
// literals the report page shows; every other number on it comes from runs
// the report makes. Each is shown marked as the paper's.
//
// The paper's times are milliseconds on a Pentium II 400 MHz (MMX) with a
// Voodoo3 card, T&L in software; vpsim's are modelled cycles of the on-chip
// T&L unit. Only ratios (speed-ups) compare directly.
#ifndef VPSIM_REPORT_PAPER_NUMBERS_H_
#define VPSIM_REPORT_PAPER_NUMBERS_H_

#include <array>

namespace vpsim::report::paper {

// Table 1, one column per model.
struct Table1Column {
  const char* model;
  double triangles_thousands;
  double float_transform_ms, float_lighting_ms, float_other_ms, float_total_ms;
  double vp_transform_ms, vp_lighting_ms, vp_other_ms, vp_total_ms;
  double speedup;
  double object_rms, object_max, image_rms;
};

inline constexpr std::array<Table1Column, 6> kTable1 = {{
    {"Bunny", 69, 61, 469, 56, 586, 17, 79, 42, 138, 4.25, 1.3e-4, 3.0e-4, 8.5e-3},
    {"DHFR", 145, 130, 1042, 108, 1280, 33, 155, 87, 275, 4.65, 1.3e-4, 3.1e-4, 8.8e-3},
    {"Dragon", 202, 185, 1374, 167, 1726, 46, 212, 127, 385, 4.48, 1.2e-4, 3.0e-4, 8.7e-3},
    {"Venus", 268, 230, 1830, 218, 2278, 59, 280, 160, 499, 4.57, 1.2e-4, 2.9e-4, 6.0e-3},
    {"AMR", 376, 330, 2503, 298, 3131, 83, 337, 212, 632, 4.96, 1.1e-4, 2.6e-4, 8.4e-3},
    {"Buddha", 1087, 968, 7481, 902, 9351, 235, 882, 616, 1733, 5.40, 1.2e-4, 3.1e-4, 7.0e-3},
}};

// Tables 2 and 3 (AMR dataset): per output precision, add and multiply for
// the conventional, spatial and spatio-temporal methods.
struct CoherenceRow {
  int output_bits;
  double conventional_add, conventional_mult, spatial_add, spatial_mult,
      spatio_temporal_add, spatio_temporal_mult;
};

// Average number of bits per vertex coordinate operated upon.
inline constexpr std::array<CoherenceRow, 4> kTable2 = {{
    {32, 32, 32, 42.21, 31.55, 54.08, 29.23},
    {16, 16, 16, 12.95, 7.77, 13.77, 4.02},
    {8, 8, 8, 1.35, 0.66, 0.77, 0.08},
    {4, 4, 4, 0.03, 0.02, 0.01, 0.001},
}};

// Average number of equivalent 32-bit operations per vertex coordinate (one
// 32-bit operation = two 16-bit = four 8-bit = eight 4-bit).
inline constexpr std::array<CoherenceRow, 4> kTable3 = {{
    {32, 6, 8, 7.92, 7.89, 10.14, 7.31},
    {16, 3, 4, 2.43, 1.94, 2.58, 1.01},
    {8, 1.5, 2, 0.25, 0.17, 0.14, 0.02},
    {4, 0.75, 1, 0.01, 0.004, 0.002, 0.0002},
}};

// §8 on Figure 9 (AMR model): average bits per vertex coordinate.
inline constexpr double kFigure9AverageBits = 4.18;

}  // namespace vpsim::report::paper

#endif  // VPSIM_REPORT_PAPER_NUMBERS_H_
