// The host's half of §6.1: from the GL lighting state to the chip's light
// setup (chip_model/lighting_unit.h). Every light x material product is
// formed here in double precision and quantised once on the chip, so no
// product of two n-bit values loses a bit (§6.1); spot directions are made
// unit length; the normal matrix (inverse transpose of the modelview, with
// VP_RESCALE_NORMAL folded in) is computed in full precision (§7.2).
#ifndef VPSIM_DRIVER_LIGHTING_SETUP_H_
#define VPSIM_DRIVER_LIGHTING_SETUP_H_

#include "chip_model/lighting_unit.h"
#include "core/lighting_state.h"
#include "driver/bounding_cube.h"

namespace vpsim {

// eye_from_vertex: eye space from the vertex block's coordinates (the
// modelview for float32, modelview x object_from_normalized for fixed point).
// cube: the draw's object-space bounding cube, or null; with it each local
// light's attenuation bound is taken at the nearest point of the cube's
// bounding sphere, without it at distance 0 (1/kc).
void BuildChipLightingSetup(const LightingState& state, const double modelview[16],
                            const double eye_from_vertex[16], const BoundingCube* cube,
                            int colour_bits, ChipLightingSetup* out);

}  // namespace vpsim

#endif  // VPSIM_DRIVER_LIGHTING_SETUP_H_
