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
//
// The colour contract at GL's two switches (ColourErrorLsb). GL's colour
// jumps where N.L crosses 0 with a specular term (f_i: specular only where
// N.L > 0) and where the spot cosine crosses cos(cutoff); the jump can be the
// whole specular term (scenes/molecule.yaml: 194 LSB, with the light exactly
// perpendicular to sphere equators' normals, in fixed point and float32
// alike). No finite input precision decides a case that is exactly on the
// switch, so the rule is: the chip keeps its N.L and spot cosine within
// LightingBranchMargin(n) = 2^-(n+2) of exact (core/lighting_state.h; the
// driver's position bits and the unit's widths are planned for it), and
// where the exact value is within that margin of the switch, the chip's
// colour may be within 1 LSB of GL's colour evaluated on either side (one
// choice per light and switch, the same for all channels). Elsewhere the
// switch is GL's. We keep GL's discontinuous equation rather than a
// continuous one (e.g. a specular term faded in over N.L in [0, margin]),
// because the float32 path must match Mesa, which evaluates GL's f_i as
// specified (its fixed-function vertex program, src/mesa/main/ffvertex_prog.c,
// builds the terms with LIT, whose specular is 0 unless N.L > 0), and the
// contract must hold against GL's colours, not a redefinition of them.
#include "core/lighting_state.h"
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

// The contract's check of one vertex: the largest error over the RGBA
// channels, in LSB of colour_bits (levels 2^n - 1), of the chip's colour
// against LightVertexReference, taking the choice of either side at each
// switch within LightingBranchMargin (above) that gives the smallest error.
// *choices (may be null): how many colours were accepted (1: no switch near).
double ColourErrorLsb(const LightingState& state, const double eye[3],
                      const double normal[3], const double color[4],
                      const double chip[4], int colour_bits, int* choices = nullptr);

}  // namespace vpsim::analysis

#endif  // VPSIM_ANALYSIS_LIGHTING_REFERENCE_H_
