#include "analysis/image_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/check.h"

namespace vpsim::analysis {

std::string ImageError::BriefReport() const {
  if (!available) return "image error unavailable: " + unavailable_reason;
  char text[256];
  std::snprintf(text, sizeof text,
                "e_rms %.4g (max channel %.4g), %llu of %llu pixels differ, %llu covered, "
                "%llu triangles drawn, %llu skipped",
                rms, max_channel_difference, (unsigned long long)differing_pixels,
                (unsigned long long)pixels, (unsigned long long)covered_pixels,
                (unsigned long long)triangles_drawn, (unsigned long long)triangles_skipped);
  return text;
}

ImageError CompareImages(const std::vector<uint8_t>& estimate,
                         const std::vector<uint8_t>& original, int width, int height) {
  VPSIM_CHECK(width > 0 && height > 0);
  const size_t pixels = size_t(width) * size_t(height);
  VPSIM_CHECK(estimate.size() == 4 * pixels && original.size() == 4 * pixels);
  ImageError e;
  e.available = true;
  e.pixels = pixels;
  // Integer sums of squared 8-bit differences: exact, whatever the order.
  uint64_t sum_squared = 0;
  int max_difference = 0;
  for (size_t p = 0; p < pixels; ++p) {
    const uint8_t* a = &estimate[4 * p];
    const uint8_t* b = &original[4 * p];
    bool differs = false;
    for (int c = 0; c < 3; ++c) {
      const int d = int(a[c]) - int(b[c]);
      sum_squared += uint64_t(d * d);
      max_difference = std::max(max_difference, std::abs(d));
      differs |= d != 0;
    }
    if (differs) ++e.differing_pixels;
    if (b[0] != 0 || b[1] != 0 || b[2] != 0) ++e.covered_pixels;
  }
  e.rms = std::sqrt(double(sum_squared) / (3.0 * double(pixels))) / 255.0;
  e.max_channel_difference = max_difference / 255.0;
  return e;
}

ImageErrorMeter::ImageErrorMeter(int width, int height) : width_(width), height_(height) {
  rasteriser_ = OsmesaRasteriser::Create(width, height, &why_not_);
}

ImageError ImageErrorMeter::Measure(const FrameVertices& frame,
                                    const std::vector<uint32_t>& indices) {
  VPSIM_CHECK(frame.chip.size() == frame.reference.size() &&
              frame.drawable.size() == frame.chip.size());
  VPSIM_CHECK(indices.size() % 3 == 0);
  if (rasteriser_ == nullptr) {
    ImageError e;
    e.unavailable_reason = why_not_;
    return e;
  }
  kept_.clear();
  uint64_t skipped = 0;
  for (size_t t = 0; t < indices.size(); t += 3) {
    const uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
    VPSIM_CHECK(a < frame.chip.size() && b < frame.chip.size() && c < frame.chip.size());
    if (frame.drawable[a] && frame.drawable[b] && frame.drawable[c]) {
      kept_.insert(kept_.end(), {a, b, c});
    } else {
      ++skipped;
    }
  }
  rasteriser_->Draw(frame.chip, kept_, &estimate_);
  rasteriser_->Draw(frame.reference, kept_, &original_);
  ImageError e = CompareImages(estimate_, original_, width_, height_);
  e.triangles_drawn = kept_.size() / 3;
  e.triangles_skipped = skipped;
  return e;
}

}  // namespace vpsim::analysis
