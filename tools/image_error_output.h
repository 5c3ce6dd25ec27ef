// What vpsim run writes of the image-space error (analysis/image_error.h),
// for mesh runs and scene runs alike: a frame's two pictures and their
// difference as BMP files, the frame's JSON fields and the run's summary.
#ifndef VPSIM_TOOLS_IMAGE_ERROR_OUTPUT_H_
#define VPSIM_TOOLS_IMAGE_ERROR_OUTPUT_H_

#include <string>
#include <vector>

#include "analysis/image_error.h"
#include "core/status.h"
#include "tools/json_writer.h"
#include "tools/run_command.h"

namespace vpsim {

// OUT_DIR/frame_K_chip.bmp, _reference.bmp and _difference.bmp (x8) of the
// meter's last pictures. Errors name the file.
Status WriteImageErrorPictures(const analysis::ImageErrorMeter& meter,
                               const std::string& out_dir, int frame,
                               int width, int height);
// "image_error": {available, rms, ...} or {available: false,
// unavailable_reason}.
void WriteImageErrorJson(const analysis::ImageError& error, JsonWriter* json);
// One line: mean and largest e_rms over the frames, or why unavailable.
void PrintImageErrorSummary(const analysis::ImageErrorMeter& meter,
                            const std::vector<FrameResult>& frames);

}  // namespace vpsim

#endif  // VPSIM_TOOLS_IMAGE_ERROR_OUTPUT_H_
