// The double-precision reference for fixed-function lighting (GL 2.1
// §2.14.1, the equation the paper's §6 uses), written from the specification
// independently of the chip's lighting unit so that a shared mistake cannot
// hide. The chip's fixed-point colours are checked against it to 1 LSB of the
// requested colour bits, and its float32 colours against Mesa.
//
// Where GL leaves a case undefined, vpsim defines it the same way in the
// reference and on the chip (chip_model/lighting_unit.h):
//  - a zero-length normal (with or without VP_NORMALIZE) is the zero vector:
//    no diffuse or specular light, only emission and ambient;
//  - a local light exactly at the vertex has VP = 0 (no diffuse, specular or
//    spot direction), and its attenuation is evaluated at d = 0;
//  - a zero half vector (light straight behind the viewer) gives no specular.
// 0^0 = 1 (GL: shininess 0 lights every front-lit vertex fully specular).
// Only front-face lighting: VP_LIGHT_MODEL_TWO_SIDE is not modelled.
#ifndef VPSIM_ANALYSIS_LIGHTING_REFERENCE_H_
#define VPSIM_ANALYSIS_LIGHTING_REFERENCE_H_

#include "core/lighting_state.h"

namespace vpsim::analysis {

// GL's normal matrix: the inverse transpose of the modelview's upper 3x3
// (column-major, 9 entries), scaled for VP_RESCALE_NORMAL by 1 / the length
// of the inverse's third row (GL 2.1 §2.11.3).
void ReferenceNormalMatrix(const double modelview[16], bool rescale_normal,
                           double normal_matrix[9]);

// One vertex: eye-space position, eye-space normal (already through the
// normal matrix; normalised here if state.normalize), the current or array
// colour (used by VP_COLOR_MATERIAL, and as the output when lighting is off).
// out: RGBA clamped to [0, 1].
void LightVertexReference(const LightingState& state, const double eye[3],
                          const double normal[3], const double color[4],
                          double out[4]);

}  // namespace vpsim::analysis

#endif  // VPSIM_ANALYSIS_LIGHTING_REFERENCE_H_
