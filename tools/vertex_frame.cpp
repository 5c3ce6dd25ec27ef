#include "tools/vertex_frame.h"

#include <sys/stat.h>

#include <chrono>
#include <cstdio>

#include "viz/bits_picture.h"
#include "viz/display.h"

namespace vpsim {

Status WriteVertexFrameFiles(const viz::MeshView& view,
                             const viz::FrameVertexData& data,
                             const viz::FrameCamera& camera,
                             const std::string& out_dir, int frame,
                             bool picture, const std::string& title,
                             bool quiet, RunResult* result) {
  const std::string base = out_dir + "/frame_" + std::to_string(frame);
  const auto start = std::chrono::steady_clock::now();
  if (Status s = viz::WriteFrameVtp(view, data, base + ".vtp"); !s.ok()) {
    return Status::Error("vpsim run: " + s.message());
  }
  result->vtp_write_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  result->viz_files.push_back(base + ".vtp");
  if (!quiet) {
    struct stat st {};
    stat((base + ".vtp").c_str(), &st);
    std::printf("wrote %s.vtp (%lld bytes, %.1f ms)\n", base.c_str(),
                (long long)st.st_size, 1e3 * result->vtp_write_seconds);
  }
  if (!picture) return Status::Ok();
  std::string why;
  if (!viz::DisplayAvailable(&why)) {
    result->picture_message = "vpsim run: " + base +
                              "_bits.png not written: " +
                              viz::NoDisplayMessage(why) + " (" + base +
                              ".vtp was written)";
    std::fprintf(stderr, "%s\n", result->picture_message.c_str());
    return Status::Ok();
  }
  viz::PictureOptions options;
  options.title = title;
  if (Status s = viz::RenderBitsPicture(view, data, camera, options,
                                        base + "_bits.png");
      !s.ok()) {
    return Status::Error("vpsim run: " + s.message());
  }
  result->viz_files.push_back(base + "_bits.png");
  if (!quiet) std::printf("wrote %s_bits.png\n", base.c_str());
  return Status::Ok();
}

}  // namespace vpsim
