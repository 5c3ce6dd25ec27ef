// `vpsim run SCENE`: draws a scene file's objects (workloads/scene.h) along
// its camera path through the driver API on the simulated chip and, with the
// same matrices, through the double-precision reference; per frame it prints
// and writes (frames.csv, frames.json) what `vpsim run` does for one mesh.
//
// Each mesh is uploaded once into static buffers; each instance is one
// vpLoadMatrixd (view x model) and one vpDrawElements. From the command
// line, --chip, --mode and --frames (the first N frames of the path)
// override the scene; --out, --quiet and --fidelity apply; the other
// options (--mesh, --width, ..., and --dump-frame, not built for scenes)
// are errors naming the option.
#ifndef VPSIM_TOOLS_SCENE_RUN_H_
#define VPSIM_TOOLS_SCENE_RUN_H_

#include "core/status.h"
#include "tools/run_command.h"

namespace vpsim {

Status RunScene(const RunOptions& options, RunResult* result);

}  // namespace vpsim

#endif  // VPSIM_TOOLS_SCENE_RUN_H_
