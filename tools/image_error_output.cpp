#include "tools/image_error_output.h"

#include <algorithm>
#include <cstdio>

#include "analysis/bmp_image.h"

namespace vpsim {

Status WriteImageErrorPictures(const analysis::ImageErrorMeter& meter,
                               const std::string& out_dir, int frame,
                               int width, int height) {
  const std::string prefix = out_dir + "/frame_" + std::to_string(frame) + "_";
  Status s = analysis::WriteBmp(prefix + "chip.bmp", meter.estimate(), width,
                                height);
  if (s.ok()) {
    s = analysis::WriteBmp(prefix + "reference.bmp", meter.original(), width,
                           height);
  }
  if (s.ok()) {
    s = analysis::WriteBmp(
        prefix + "difference.bmp",
        analysis::DifferencePicture(meter.estimate(), meter.original(), 8),
        width, height);
  }
  if (!s.ok()) return Status::Error("vpsim run: " + s.message());
  return Status::Ok();
}

void WriteImageErrorJson(const analysis::ImageError& e, JsonWriter* json) {
  json->Key("image_error");
  json->BeginObject();
  json->Field("available", e.available);
  if (e.available) {
    json->Field("rms", e.rms);
    json->Field("max_channel_difference", e.max_channel_difference);
    json->Field("pixels", e.pixels);
    json->Field("differing_pixels", e.differing_pixels);
    json->Field("covered_pixels", e.covered_pixels);
    json->Field("triangles_drawn", e.triangles_drawn);
    json->Field("triangles_skipped", e.triangles_skipped);
  } else {
    json->Field("unavailable_reason", e.unavailable_reason);
  }
  json->EndObject();
}

void PrintImageErrorSummary(const analysis::ImageErrorMeter& meter,
                            const std::vector<FrameResult>& frames) {
  if (!meter.available()) {
    std::printf("image-space e_rms unavailable: %s\n",
                meter.unavailable_reason().c_str());
    return;
  }
  double sum_rms = 0, max_rms = 0;
  for (const FrameResult& f : frames) {
    sum_rms += f.image_error.rms;
    max_rms = std::max(max_rms, f.image_error.rms);
  }
  std::printf(
      "image-space e_rms (R, G, B in [0, 1]): mean %.3e, max %.3e over %zu "
      "frames\n",
      sum_rms / double(std::max<size_t>(frames.size(), 1)), max_rms,
      frames.size());
}

}  // namespace vpsim
