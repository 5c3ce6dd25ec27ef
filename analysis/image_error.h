// Image-space error, the last row of the paper's Table 1 (§8):
//
//   e_rms = [ 1/(MN) sum_x sum_y (f^(x, y) - f(x, y))^2 ]^(1/2)
//
// f is the picture of the double-precision reference (positions from
// analysis/reference_pipeline.h, colours from analysis/lighting_reference.h),
// f^ the picture of the chip's output vertices (VPoutputvertex), both drawn
// by the same rasteriser (analysis/osmesa_rasteriser.h) at the frame's
// viewport size M x N. The paper measures "the difference between the R, G, B
// color components"; here each of the three channels is a value in [0, 1]
// (the 8-bit framebuffer value / 255) and the three are pooled:
//
//   e_rms = sqrt( sum_{x,y} sum_{c in R,G,B} (f^_c - f_c)^2 / (3 M N) ),
//
// i.e. the root of the mean squared channel difference over every channel of
// every pixel, background included (the paper divides by the image size
// MN). Alpha is not compared.
//
// Which triangles are drawn: a triangle goes into both pictures when each of
// its vertices is inside the view volume per the reference and not clipped
// by the chip (the vertices the position error compares); the others go into
// neither, so a triangle that crosses the view-volume boundary is missing
// from both pictures (counted in triangles_skipped). Neither the chip nor the
// reference clips triangles, only classifies vertices, so this is where the
// model stops being a full renderer.
#ifndef VPSIM_ANALYSIS_IMAGE_ERROR_H_
#define VPSIM_ANALYSIS_IMAGE_ERROR_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "analysis/osmesa_rasteriser.h"

namespace vpsim::analysis {

struct ImageError {
  // False when there is no rasteriser (no OSMesa): every number below is 0
  // and unavailable_reason says why. Never a made-up value.
  bool available = false;
  std::string unavailable_reason;
  double rms = 0;  // e_rms above, channel units ([0, 1])
  double max_channel_difference = 0;  // largest |f^_c - f_c| of any channel
  uint64_t pixels = 0;                // M N
  uint64_t differing_pixels = 0;      // any of R, G, B differs
  uint64_t covered_pixels = 0;        // not background in the reference picture
  uint64_t triangles_drawn = 0;
  uint64_t triangles_skipped = 0;     // a vertex outside or clipped (above)

  std::string BriefReport() const;
};

// e_rms of two RGBA8 pictures of width x height (rows in either order, the
// same in both); CHECKs that both hold width * height * 4 bytes. Fills rms,
// max_channel_difference, pixels, differing_pixels, covered_pixels (a pixel
// of `original` that is not black) and sets available.
ImageError CompareImages(const std::vector<uint8_t>& estimate,
                         const std::vector<uint8_t>& original, int width, int height);

// One frame's vertices for the meter: the chip's and the reference's, index
// for index the same source vertex.
struct FrameVertices {
  std::vector<RasterVertex> chip, reference;
  // Per vertex: inside per the reference and not clipped by the chip.
  std::vector<uint8_t> drawable;
};

// Draws both pictures of a frame and compares them. One per run: it keeps
// the rasteriser (context creation costs milliseconds).
class ImageErrorMeter {
 public:
  // width x height is the viewport the frames use. Without a rasteriser the
  // meter still works and every Measure() is unavailable, with the reason.
  ImageErrorMeter(int width, int height);
  bool available() const { return rasteriser_ != nullptr; }
  const std::string& unavailable_reason() const { return why_not_; }

  // indices: the frame's triangles, three per triangle, into the vertex
  // arrays of `frame` (CHECKed, as the arrays' sizes agree). The last
  // pictures stay readable through estimate() and original() (RGBA8,
  // bottom row first) until the next call.
  ImageError Measure(const FrameVertices& frame, const std::vector<uint32_t>& indices);
  const std::vector<uint8_t>& estimate() const { return estimate_; }
  const std::vector<uint8_t>& original() const { return original_; }

 private:
  int width_, height_;
  std::unique_ptr<OsmesaRasteriser> rasteriser_;
  std::string why_not_;
  std::vector<uint32_t> kept_;
  std::vector<uint8_t> estimate_, original_;
};

}  // namespace vpsim::analysis

#endif  // VPSIM_ANALYSIS_IMAGE_ERROR_H_
