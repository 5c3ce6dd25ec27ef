// `vpsim run SCENE`: draws a scene file's objects (workloads/scene.h) along
// its camera path through the driver API on the simulated chip and, with the
// same matrices, through the double-precision reference; per frame it prints
// and writes (frames.csv, frames.json) what `vpsim run` does for one mesh.
//
// Each mesh is uploaded once into static buffers; each instance is one
// vpLoadMatrixd (view x model) and one vpDrawElements.
//
// A scene with lights is lit (§6): its meshes' normals go in the same static
// buffer (vpNormalPointer), VP_LIGHTING and VP_NORMALIZE are on, each light
// is VP_LIGHT0 + i, its position and spot direction set every frame with the
// view matrix loaded (so they are world coordinates and stay put as the
// camera moves), and each draw gets its object's material (GL's default one
// for an object without). Every output vertex's colour is checked against
// the double lighting reference (analysis/lighting_reference.h) lit at the
// client's float positions and normals: max_colour_lsb and
// colour_violations (over 1 LSB of VP_COLOR_BITS, 8) per frame, printed and
// written to frames.csv and frames.json. A scene without lights makes
// exactly the calls it made before lighting (transform only, no normals). From the command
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
