// Pictures as uncompressed 24-bit BMP files: the format every browser shows
// that needs no library to write (the report page links the image-space
// error's pictures, analysis/image_error.h). Rows bottom-up, as GL and BMP
// both store them.
#ifndef VPSIM_ANALYSIS_BMP_IMAGE_H_
#define VPSIM_ANALYSIS_BMP_IMAGE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace vpsim::analysis {

// rgba8: width * height * 4 bytes, bottom row first (CHECKed); alpha is
// dropped. An error names the path when the file cannot be written.
Status WriteBmp(const std::string& path, const std::vector<uint8_t>& rgba8, int width,
                int height);

// |a - b| per channel times `gain`, clamped to 255 (a picture of where two
// pictures differ, for the eye; the numbers are in ImageError). Alpha 255.
std::vector<uint8_t> DifferencePicture(const std::vector<uint8_t>& a,
                                       const std::vector<uint8_t>& b, int gain);

}  // namespace vpsim::analysis

#endif  // VPSIM_ANALYSIS_BMP_IMAGE_H_
