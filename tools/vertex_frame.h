// The files of a run's vertex frame (vpsim run --vtp-frame / --picture-frame,
// viz/): the .vtp with the per-vertex arrays and, for the picture frame, the
// PNG coloured by bits per coordinate. Shared by mesh runs and scene runs
// (whose frame is every draw's geometry in world coordinates).
#ifndef VPSIM_TOOLS_VERTEX_FRAME_H_
#define VPSIM_TOOLS_VERTEX_FRAME_H_

#include <string>

#include "core/status.h"
#include "tools/run_command.h"
#include "viz/frame_data.h"
#include "viz/frame_export.h"

namespace vpsim {

// Writes OUT_DIR/frame_K.vtp and, when `picture`, OUT_DIR/frame_K_bits.png
// (titled `title`), recording them in result->viz_files and the .vtp's write
// time in result->vtp_write_seconds. Without an X display the PNG is not
// drawn: result->picture_message says why (also printed to stderr) and the
// call succeeds. Errors name the file.
Status WriteVertexFrameFiles(const viz::MeshView& view,
                             const viz::FrameVertexData& data,
                             const viz::FrameCamera& camera,
                             const std::string& out_dir, int frame,
                             bool picture, const std::string& title,
                             bool quiet, RunResult* result);

}  // namespace vpsim

#endif  // VPSIM_TOOLS_VERTEX_FRAME_H_
