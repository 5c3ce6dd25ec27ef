// The fitted fidelity level (fit/fitted_level.h) on an API context: vp.h
// has no call for it, since it needs a model file that vpsim fit writes, so
// the programs that offer it (vpsim run, scenes included, and vpsim replay)
// install it here, on a context that has not ended a frame yet.
#ifndef VPSIM_TOOLS_FITTED_CONTEXT_H_
#define VPSIM_TOOLS_FITTED_CONTEXT_H_

#include <string>

#include "vpsim/vp.h"
#include "core/status.h"

namespace vpsim {

// Reads fit.json (fit/model_file.h) and puts the fitted level in the place
// of the context's chip, with the chip's own configuration: from then on
// each frame's statistics are the driver's plus group "fitted", and
// vpGetFrameStats reports the predicted frame cycles and the stream's bus
// bytes. Errors: the model file's, naming it. The context must not have
// ended a frame (Driver::set_frame_predictor CHECKs that).
Status UseFittedLevel(VPcontext* context, const std::string& model_path);

}  // namespace vpsim

#endif  // VPSIM_TOOLS_FITTED_CONTEXT_H_
