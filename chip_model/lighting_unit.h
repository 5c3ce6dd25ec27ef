// The chip's lighting unit (paper §6): the OpenGL lighting equation per
// vertex, in fixed point for variable-precision streams and in IEEE single
// precision for the float32 baseline, with the SIMD issues each costs.
//
// What the unit receives (kSetLighting, stream_format.h) is already reduced
// by the driver as §6.1 asks: every light x material product (ambient,
// diffuse, specular, and emission + global ambient x material ambient) is
// formed on the host in full precision and quantised once, so none of them
// loses a bit to an n-bit multiply; light positions are in eye space and
// spot directions unit length.
//
// Fixed-point arithmetic (LightFixed), per vertex and light:
//  - the eye-space normal and light vector are held at `wide` fraction bits
//    (block floating point for the light vector: an exponent from its largest
//    component, so a light near the vertex loses nothing to range);
//  - unit vectors from a reciprocal-square-root table (2^16 entries indexed
//    by the rounded top bits, §6.1.3) and one Newton step, all in integers;
//  - N.L and the diffuse and ambient terms on the narrow path (`narrow`
//    fraction bits), N.H, the specular power (repeated squaring) and the
//    spotlight power on the wide path: §6.1.4's 6-7 bits lost to a power of
//    up to 128 are paid only where a power is taken;
//  - the attenuation 1/(kc + kl d + kq d^2) in the reciprocal unit, rounded
//    to `wide` bits.
// Widths, the guarantee and where it stops: see PlanLightingPrecision.
// GL's two switches (inside the spot cone or not; N.L > 0 or not, for the
// specular term) are decided on the unit's own cosines. Their error is
// within LightingBranchMargin (core/lighting_state.h) of exact, so a vertex
// decided the other way than GL is within that margin of the switch, where
// the colour contract takes either side (analysis/lighting_reference.h): no
// finite width decides a vertex exactly on a switch (the colour jumps), and
// a double-precision redo of the decision on the chip's own rounded inputs
// would not either. Half vectors shorter than 1/2 (normalising would double
// the error) are evaluated on the wide fallback path (double precision),
// counted (`fallbacks`) and charged lighting_fallback_issues each.
//
// Skipped, at no cost (and counted): disabled lights (never sent), terms whose
// product is zero (ambient, diffuse, specular), the spot test of a light with
// cutoff 180, and all light of a black material (every product zero).
//
// §6.2 incremental light vectors: for a local light, the next vertex's light
// vector is L1 + V (V the vertex step over the distance to the light) where
// ||V||^2 / 2 (the error bound of §6.2) is below half a wide LSB; counted as
// `incremental`. On real meshes this almost never holds at 8-bit colour
// (||V|| <= 2^-11.5 needed), so the saving is small; the rule is kept exact.
#ifndef VPSIM_CHIP_MODEL_LIGHTING_UNIT_H_
#define VPSIM_CHIP_MODEL_LIGHTING_UNIT_H_

#include <cstdint>
#include <vector>

#include "chip_model/chip_config.h"
#include "chip_model/simd.h"

namespace vpsim {

// One enabled light as the chip holds it.
struct ChipLight {
  double position[4] = {0, 0, 1, 0};   // eye space; w = 0 directional
  double spot_direction[3] = {0, 0, -1};  // unit length
  double spot_exponent = 0;            // [0, 128]
  double spot_cutoff = 180;            // degrees; 180 = no spotlight
  double attenuation[3] = {1, 0, 0};   // kc, kl, kq >= 0
  // Host-formed products, RGB (light x material; or the light's own colour
  // where the colour material replaces that property, `color_material`).
  double ambient[3] = {0, 0, 0};
  double diffuse[3] = {0, 0, 0};
  double specular[3] = {0, 0, 0};
  // Upper bound of the attenuation over the draw's vertices (the driver's,
  // from the distance of the light to the geometry's bounding cube); 0: no
  // bound known (kc = 0 and the light may touch the geometry).
  double attenuation_bound = 1;
};

// Bits of ChipLightingSetup::color_material: which products are multiplied by
// the vertex colour on the chip.
inline constexpr uint32_t kColorMaterialEmission = 1;  // scene += colour
inline constexpr uint32_t kColorMaterialAmbient = 2;
inline constexpr uint32_t kColorMaterialDiffuse = 4;
inline constexpr uint32_t kColorMaterialSpecular = 8;

struct ChipLightingSetup {
  bool enabled = false;
  bool local_viewer = false;
  bool normalize = false;       // normalise the eye-space normal
  uint32_t color_material = 0;  // kColorMaterial* bits
  int colour_bits = 8;          // output colour bits per channel, 1..16
  // Eye space from the vertex block's coordinates (normalised for fixed
  // point, object for float32), column-major; and the normal matrix
  // (column-major 3x3, rescale folded in).
  double eye_from_vertex[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  double normal_matrix[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  // Scene colour: scene_base + scene_factor * vertex colour (RGB; the colour
  // material for emission or ambient makes the factor nonzero), and alpha.
  double scene_base[3] = {0, 0, 0};
  double scene_factor[3] = {0, 0, 0};
  double alpha = 1;             // material diffuse alpha
  bool alpha_from_color = false;  // the colour material replaces diffuse
  double shininess = 0;         // [0, 128]
  std::vector<ChipLight> lights;  // the enabled ones, at most 8
};

// Fraction bits of the two fixed-point paths and whether the 1-LSB guarantee
// holds for this setup.
//
// The guarantee: every output channel within 1 LSB of round(c (2^n - 1)) for
// the exact colour c of the same inputs (n = colour_bits), for unit normals or
// VP_NORMALIZE, and for unnormalised normals no longer than 1. The final
// rounding takes 1/2 LSB, so the lit value must be within 2^-(n+1) before it.
// Error budget (derived in lighting_unit.cpp, PlanLightingPrecision): each
// power s (specular shininess, spot exponent) multiplies the error of its dot
// product (<= 4 wide LSB: two unit vectors of 1 LSB each, sqrt(3) from §6.1.2,
// plus the rounding of the sum) and adds one LSB per squaring, together
// <= 8 s wide LSB; the diffuse path <= 8 narrow LSB; each light's error is
// scaled by its products and its attenuation bound and the lights' errors add.
// Half the budget goes to each path:
//   wide   = n + 2 + 3 + ceil(log2(sum_i A_i (spot_i P_i + s S_i)))
//   narrow = n + 2 + 3 + ceil(log2(1 + sum_i A_i D_i))
// With a positional light or a local viewer the vertex positions' error
// takes half of the budget (driver/position_lighting_bound.h, which the
// planner's position bits meet) and each path gets one bit more.
// The same budget keeps the chip's N.L and spot cosine within half of
// LightingBranchMargin (core/lighting_state.h) for its normal's share: the
// normal travels at wide + 1 >= n + 7 bits (block exponent), so its
// direction is within about 2^-(n+5) for a normal matrix of condition up to 4,
// and the switch decisions within 8 wide LSB are redone exactly.
// (A_i attenuation bound, P_i the light's largest ambient + diffuse +
// specular product, S_i and D_i its largest specular and diffuse products,
// spot_i its spot exponent or 0 without a spotlight, s the shininess, each
// at least 1). For one white light, shininess 128, no spot and n = 8:
// wide = 20 and narrow = 14. So this chip takes m = n + 12 on the wide path,
// not the paper's n + 9 (§6.1.5): the paper counts the error in the (m+1)th
// bit, a dot product of 1-2 bits and no rounding inside the power; here the
// final rounding to n bits, the power's own roundings and the sum over
// lights are in the bound. Where no power is taken, n + 6 suffices. Widths above kMaxLightingFractionBits, or an unbounded
// attenuation, are capped: guaranteed = false (counted as unguaranteed).
struct LightingPrecision {
  int wide = 0;    // fraction bits
  int narrow = 0;
  bool guaranteed = true;
  // Lane operand widths: sign + one integer bit + fraction.
  int wide_operand_bits() const { return wide + 2; }
  int narrow_operand_bits() const { return narrow + 2; }
};
inline constexpr int kMaxLightingFractionBits = 30;
LightingPrecision PlanLightingPrecision(const ChipLightingSetup& setup);

// Counts of one batch (added to, not reset).
struct LightingCounts {
  uint64_t lit_vertices = 0;
  uint64_t light_evaluations = 0;    // vertex x enabled light
  uint64_t skipped_terms = 0;        // zero-product terms not evaluated
  uint64_t skipped_spot_tests = 0;   // cutoff 180
  uint64_t black_vertices = 0;       // every product zero: nothing lit
  uint64_t incremental = 0;          // §6.2 light vectors
  uint64_t fallbacks = 0;            // short half vectors done in double
  uint64_t unguaranteed_vertices = 0;
  uint64_t narrow_ops = 0, wide_ops = 0, wide32_ops = 0;  // lane operations
  SimdPacking packing;               // this unit's issues
  // The same operations on 32-bit lanes: the float32 baseline.
  SimdPacking baseline_packing;
};

// Inputs: eye-space positions and normals (after the normal matrix), and the
// vertex colours (null: white) of `count` vertices, SoA. Output: RGBA in
// [0, 1]: fixed point gives k / (2^n - 1), float32 the float value.
struct LightingBatch {
  const double* ex;
  const double* ey;
  const double* ez;
  const double* nx;
  const double* ny;
  const double* nz;
  const double* color;  // 4 per vertex, or null
  size_t count;
  double* out;          // 4 per vertex
};

void LightFixed(const ChipConfig& config, const ChipLightingSetup& setup,
                const LightingBatch& batch, LightingCounts* counts);
// IEEE single precision throughout (positions and normals are rounded to
// float on entry): the float32 baseline, on 32-bit lanes.
void LightFloat(const ChipConfig& config, const ChipLightingSetup& setup,
                const LightingBatch& batch, LightingCounts* counts);

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_LIGHTING_UNIT_H_
