// OpenGL 1.x fixed-function lighting state (GL 2.1 §2.14.1), as the API holds
// it after validation: what the driver turns into the chip's light setup and
// what the double-precision reference (analysis/lighting_reference.h) lights
// with. Shared by api, driver and analysis, so it lives in core.
//
// Units and frames: light positions and spot directions are in eye
// coordinates (the API transforms them by the modelview current at the
// vpLight call, as GL does); colours are linear RGBA, any finite value (GL
// does not clamp light or material colours, only the lit result to [0, 1]).
#ifndef VPSIM_CORE_LIGHTING_STATE_H_
#define VPSIM_CORE_LIGHTING_STATE_H_

#include <array>
#include <cstdint>

namespace vpsim {

inline constexpr int kMaxLights = 8;

// The colour contract at GL's two switches, the specular term's N.L > 0 and
// the spot cone's edge (analysis/lighting_reference.h): the chip keeps its
// N.L and spot cosine within this of their exact values for n colour bits
// (half of it for the position's share, driver/position_lighting_bound.h,
// half for the normal's and the arithmetic's, chip_model/lighting_unit.h),
// and where the exact value is this close to the switch either side is
// accepted. 2^-(n+2): 2^-10 at 8 bits, an angle of 0.056 degrees.
inline double LightingBranchMargin(int colour_bits) {
  return 1.0 / double(uint64_t{1} << (colour_bits + 2));
}

struct LightSourceState {
  bool enabled = false;
  std::array<double, 4> ambient{0, 0, 0, 1};
  std::array<double, 4> diffuse{0, 0, 0, 1};   // light 0: (1, 1, 1, 1)
  std::array<double, 4> specular{0, 0, 0, 1};  // light 0: (1, 1, 1, 1)
  // Eye coordinates; w = 0: directional, toward (x, y, z).
  std::array<double, 4> position{0, 0, 1, 0};
  std::array<double, 3> spot_direction{0, 0, -1};  // eye coordinates
  double spot_exponent = 0;   // [0, 128]
  double spot_cutoff = 180;   // degrees: [0, 90] or 180 (no spotlight)
  double constant_attenuation = 1;   // >= 0
  double linear_attenuation = 0;     // >= 0
  double quadratic_attenuation = 0;  // >= 0
};

struct MaterialState {
  std::array<double, 4> ambient{0.2, 0.2, 0.2, 1.0};
  std::array<double, 4> diffuse{0.8, 0.8, 0.8, 1.0};
  std::array<double, 4> specular{0, 0, 0, 1};
  std::array<double, 4> emission{0, 0, 0, 1};
  double shininess = 0;  // [0, 128]
};

// Which material property the current colour replaces (vpColorMaterial).
enum class ColorMaterialMode : uint8_t {
  kEmission,
  kAmbient,
  kDiffuse,
  kSpecular,
  kAmbientAndDiffuse,
};

struct LightingState {
  bool lighting = false;  // VP_LIGHTING
  bool normalize = false;       // VP_NORMALIZE
  bool rescale_normal = false;  // VP_RESCALE_NORMAL
  bool color_material = false;  // VP_COLOR_MATERIAL
  ColorMaterialMode color_material_mode = ColorMaterialMode::kAmbientAndDiffuse;
  bool local_viewer = false;    // VP_LIGHT_MODEL_LOCAL_VIEWER
  bool two_side = false;        // VP_LIGHT_MODEL_TWO_SIDE (front face only)
  bool flat_shading = false;    // vpShadeModel(VP_FLAT)
  std::array<double, 4> global_ambient{0.2, 0.2, 0.2, 1.0};
  MaterialState front;  // VP_FRONT (and VP_FRONT_AND_BACK)
  MaterialState back;   // VP_BACK: kept, not lit (no two-sided lighting)
  std::array<LightSourceState, kMaxLights> lights = DefaultLights();

  static std::array<LightSourceState, kMaxLights> DefaultLights() {
    std::array<LightSourceState, kMaxLights> l{};
    l[0].diffuse = {1, 1, 1, 1};
    l[0].specular = {1, 1, 1, 1};
    return l;
  }
  int enabled_lights() const {
    int n = 0;
    for (const LightSourceState& s : lights) n += s.enabled ? 1 : 0;
    return n;
  }
};

}  // namespace vpsim

#endif  // VPSIM_CORE_LIGHTING_STATE_H_
