#include "analysis/bmp_image.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "core/check.h"

namespace vpsim::analysis {
namespace {

void Put16(std::vector<uint8_t>& out, uint32_t v) {
  out.push_back(uint8_t(v));
  out.push_back(uint8_t(v >> 8));
}
void Put32(std::vector<uint8_t>& out, uint32_t v) {
  Put16(out, v & 0xffff);
  Put16(out, v >> 16);
}

}  // namespace

Status WriteBmp(const std::string& path, const std::vector<uint8_t>& rgba8, int width,
                int height) {
  VPSIM_CHECK(width > 0 && height > 0);
  VPSIM_CHECK(rgba8.size() == size_t(width) * size_t(height) * 4);
  const uint32_t row_bytes = (uint32_t(width) * 3 + 3) & ~3u;  // rows pad to 4 bytes
  const uint32_t pixel_bytes = row_bytes * uint32_t(height);
  std::vector<uint8_t> file;
  file.reserve(54 + pixel_bytes);
  // BITMAPFILEHEADER
  file.push_back('B');
  file.push_back('M');
  Put32(file, 54 + pixel_bytes);
  Put32(file, 0);
  Put32(file, 54);
  // BITMAPINFOHEADER: positive height = bottom-up rows
  Put32(file, 40);
  Put32(file, uint32_t(width));
  Put32(file, uint32_t(height));
  Put16(file, 1);
  Put16(file, 24);
  Put32(file, 0);  // BI_RGB
  Put32(file, pixel_bytes);
  Put32(file, 2835);  // 72 dpi
  Put32(file, 2835);
  Put32(file, 0);
  Put32(file, 0);
  for (int y = 0; y < height; ++y) {
    const uint8_t* row = &rgba8[size_t(y) * size_t(width) * 4];
    for (int x = 0; x < width; ++x) {
      file.push_back(row[4 * x + 2]);
      file.push_back(row[4 * x + 1]);
      file.push_back(row[4 * x + 0]);
    }
    for (uint32_t pad = uint32_t(width) * 3; pad < row_bytes; ++pad) file.push_back(0);
  }
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(file.data()), std::streamsize(file.size()));
  if (!out) return Status::Error("cannot write " + path + ": " + std::strerror(errno));
  return Status::Ok();
}

std::vector<uint8_t> DifferencePicture(const std::vector<uint8_t>& a,
                                       const std::vector<uint8_t>& b, int gain) {
  VPSIM_CHECK(a.size() == b.size() && a.size() % 4 == 0 && gain >= 1);
  std::vector<uint8_t> d(a.size());
  for (size_t i = 0; i < a.size(); i += 4) {
    for (size_t c = 0; c < 3; ++c) {
      d[i + c] = uint8_t(std::min(255, gain * std::abs(int(a[i + c]) - int(b[i + c]))));
    }
    d[i + 3] = 255;
  }
  return d;
}

}  // namespace vpsim::analysis
