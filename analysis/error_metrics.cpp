#include "analysis/error_metrics.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>

#include "core/check.h"

namespace vpsim::analysis {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A NaN must count as an error, and NaN compares false with everything, so
// it would slip past both `> tolerance` and std::max.
double FiniteOrInfinity(double squared_error) {
  return std::isfinite(squared_error) ? squared_error : kInfinity;
}

// Within eps of the boundary of the clip cube [-1, 1]^3 (header comment):
// inside the cube grown by eps on every axis, and not inside the cube shrunk
// by eps on every axis.
bool NearClipBoundary(const WindowVertex& v, double eps_x, double eps_y,
                      double eps_z) {
  if (!(v.w > 0)) return false;
  const double ax = std::fabs(v.ndc_x);
  const double ay = std::fabs(v.ndc_y);
  const double az = std::fabs(v.ndc_z);
  const bool in_grown = ax <= 1 + eps_x && ay <= 1 + eps_y && az <= 1 + eps_z;
  const bool in_shrunk = ax < 1 - eps_x && ay < 1 - eps_y && az < 1 - eps_z;
  return in_grown && !in_shrunk;
}

std::string Format(const char* format, ...)
    __attribute__((format(printf, 1, 2)));

std::string Format(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list copy;
  va_copy(copy, args);
  const int size = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  VPSIM_CHECK(size >= 0);
  std::string text(static_cast<size_t>(size) + 1, '\0');
  std::vsnprintf(text.data(), text.size(), format, args);
  va_end(args);
  text.pop_back();  // the terminating NUL vsnprintf wrote
  return text;
}

}  // namespace

void ErrorAccumulator::Add(const std::vector<WindowVertex>& reference,
                           const ChipVertex* chip, size_t count,
                           double viewport_width, double viewport_height,
                           double depth_near, double depth_far,
                           double tolerance_px) {
  VPSIM_CHECK_MSG(reference.size() == count,
                  "reference and chip vertex counts differ");
  VPSIM_CHECK(chip != nullptr || count == 0);
  VPSIM_CHECK_MSG(viewport_width > 0 && viewport_height > 0,
                  "error metrics need a non-empty viewport");
  VPSIM_CHECK(tolerance_px >= 0);

  const double eps_x = 2 * tolerance_px / viewport_width;
  const double eps_y = 2 * tolerance_px / viewport_height;
  const double eps_z = std::max(eps_x, eps_y);
  // Window -> NDC scale per axis (GL 2.1 §2.11.1 inverted). Depth range
  // n == f leaves no NDC z to recover: the z term is 0 (header comment).
  const double ndc_per_px_x = 2 / viewport_width;
  const double ndc_per_px_y = 2 / viewport_height;
  const double depth_span = std::fabs(depth_far - depth_near);
  const double ndc_per_depth = depth_span > 0 ? 2 / depth_span : 0;

  for (size_t i = 0; i < count; ++i) {
    const WindowVertex& ref = reference[i];
    const ChipVertex& out = chip[i];
    if (ref.inside == out.clipped) {  // the two disagree on visibility
      if (NearClipBoundary(ref, eps_x, eps_y, eps_z)) {
        ++sums_.clip_boundary_disagreements;
      } else {
        ++sums_.clip_mismatches;
      }
    }
    if (!ref.inside || out.clipped) continue;

    ++sums_.compared;
    const double dx = out.x - ref.x;
    const double dy = out.y - ref.y;
    const double dz = out.z - ref.z;

    const double squared_px = FiniteOrInfinity(dx * dx + dy * dy);
    sum_squared_px_ += squared_px;
    const double px = std::sqrt(squared_px);
    sums_.max_px = std::max(sums_.max_px, px);
    if (px > tolerance_px) ++sums_.over_tolerance;

    const double depth = std::isfinite(dz) ? std::fabs(dz) : kInfinity;
    sums_.max_depth_error = std::max(sums_.max_depth_error, depth);

    const double nx = dx * ndc_per_px_x;
    const double ny = dy * ndc_per_px_y;
    // 0 * inf would be NaN: with no NDC z, a bad z shows only in depth error.
    const double nz = ndc_per_depth > 0 ? dz * ndc_per_depth : 0;
    const double squared_object = FiniteOrInfinity(nx * nx + ny * ny + nz * nz);
    sum_squared_object_ += squared_object;
    sums_.object_max = std::max(sums_.object_max, std::sqrt(squared_object));
  }
}

ScreenError ErrorAccumulator::Result() const {
  ScreenError result = sums_;
  if (result.compared > 0) {
    const double n = static_cast<double>(result.compared);
    result.rms_px = std::sqrt(sum_squared_px_ / n);
    result.object_rms = std::sqrt(sum_squared_object_ / n);
  }
  return result;
}

void ErrorAccumulator::Reset() { *this = ErrorAccumulator(); }

ScreenError CompareScreen(const std::vector<WindowVertex>& reference,
                          const ChipVertex* chip, size_t count,
                          double viewport_width, double viewport_height,
                          double depth_near, double depth_far,
                          double tolerance_px) {
  ErrorAccumulator accumulator;
  accumulator.Add(reference, chip, count, viewport_width, viewport_height,
                  depth_near, depth_far, tolerance_px);
  return accumulator.Result();
}

std::string ScreenError::BriefReport() const {
  return Format("compared %" PRIu64
                ", screen max %.3g px rms %.3g px, over tolerance %" PRIu64
                ", clip mismatches %" PRIu64 " (boundary %" PRIu64
                "), depth max %.3g, object rms %.3g max %.3g",
                compared, max_px, rms_px, over_tolerance, clip_mismatches,
                clip_boundary_disagreements, max_depth_error, object_rms,
                object_max);
}

std::string ScreenError::FullReport() const {
  return Format("vertices compared:            %" PRIu64
                "\n"
                "clip mismatches:              %" PRIu64
                "\n"
                "clip boundary disagreements:  %" PRIu64
                "\n"
                "screen error max:             %.6g px\n"
                "screen error rms:             %.6g px\n"
                "over tolerance:               %" PRIu64
                "\n"
                "depth error max:              %.6g (window depth units)\n"
                "object-space error rms:       %.6g (NDC, Table 1)\n"
                "object-space error max:       %.6g (NDC, Table 1)\n",
                compared, clip_mismatches, clip_boundary_disagreements, max_px,
                rms_px, over_tolerance, max_depth_error, object_rms,
                object_max);
}

}  // namespace vpsim::analysis
