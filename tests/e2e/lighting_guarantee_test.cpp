// The lighting guarantee (chip_model/lighting_unit.h): every channel of every
// vertex within 1 LSB of the requested colour bits against the double
// reference, over random light and material sets.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/lighting_reference.h"
#include "chip_model/chip_config.h"
#include "chip_model/lighting_unit.h"
#include "driver/lighting_setup.h"

namespace vpsim {
namespace {

constexpr double kIdentity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

struct Scene {
  LightingState state;
  std::vector<double> ex, ey, ez, nx, ny, nz, color;
};

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

void RandomUnit(std::mt19937_64& rng, double v[3]) {
  double len = 0;
  do {
    for (int k = 0; k < 3; ++k) v[k] = Uniform(rng, -1, 1);
    len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  } while (len < 0.1 || len > 1);
  for (int k = 0; k < 3; ++k) v[k] /= len;
}

std::array<double, 4> RandomColour(std::mt19937_64& rng, double zero_chance) {
  if (Uniform(rng, 0, 1) < zero_chance) return {0, 0, 0, 1};
  return {Uniform(rng, 0, 1), Uniform(rng, 0, 1), Uniform(rng, 0, 1), Uniform(rng, 0, 1)};
}

// A random light and material set and vertices that include grazing normals,
// lights at or very near a vertex and vertices near spot cone edges.
Scene RandomScene(std::mt19937_64& rng, int vertices, bool normalize, double normal_length) {
  Scene s;
  LightingState& st = s.state;
  st.lighting = true;
  st.normalize = normalize;
  st.local_viewer = Uniform(rng, 0, 1) < 0.3;
  st.color_material = Uniform(rng, 0, 1) < 0.25;
  st.color_material_mode = static_cast<ColorMaterialMode>(rng() % 5);
  st.global_ambient = RandomColour(rng, 0.2);
  st.front.ambient = RandomColour(rng, 0.2);
  st.front.diffuse = RandomColour(rng, 0.1);
  st.front.specular = RandomColour(rng, 0.2);
  st.front.emission = RandomColour(rng, 0.6);
  const double shin_pick = Uniform(rng, 0, 1);
  st.front.shininess = shin_pick < 0.2 ? 128 : shin_pick < 0.3 ? 0 : Uniform(rng, 0, 128);
  const int lights = 1 + int(rng() % kMaxLights);
  for (int i = 0; i < vertices; ++i) {
    s.ex.push_back(Uniform(rng, -2, 2));
    s.ey.push_back(Uniform(rng, -2, 2));
    s.ez.push_back(Uniform(rng, -8, -1));
    double n[3];
    RandomUnit(rng, n);
    s.nx.push_back(n[0] * normal_length);
    s.ny.push_back(n[1] * normal_length);
    s.nz.push_back(n[2] * normal_length);
    const auto c = RandomColour(rng, 0.05);
    s.color.insert(s.color.end(), c.begin(), c.end());
  }
  for (int i = 0; i < lights; ++i) {
    LightSourceState& l = st.lights[i];
    l.enabled = true;
    l.ambient = RandomColour(rng, 0.5);
    l.diffuse = RandomColour(rng, 0.1);
    l.specular = RandomColour(rng, 0.3);
    const double kind = Uniform(rng, 0, 1);
    if (kind < 0.3) {
      double d[3];
      RandomUnit(rng, d);
      const double scale = Uniform(rng, 0.1, 10);
      l.position = {d[0] * scale, d[1] * scale, d[2] * scale, 0};
    } else {
      const double w = Uniform(rng, 0, 1) < 0.2 ? Uniform(rng, 0.5, 4) : 1;
      double p[3] = {Uniform(rng, -4, 4), Uniform(rng, -4, 4), Uniform(rng, -10, 2)};
      const double near_pick = Uniform(rng, 0, 1);
      if (near_pick < 0.15) {
        // At or very near a vertex.
        const size_t v = rng() % s.ex.size();
        const double off = near_pick < 0.05 ? 0.0 : std::ldexp(1.0, -int(rng() % 30));
        p[0] = s.ex[v] + off;
        p[1] = s.ey[v] - off;
        p[2] = s.ez[v] + 0.5 * off;
      }
      l.position = {p[0] * w, p[1] * w, p[2] * w, w};
      l.constant_attenuation = Uniform(rng, 0, 1) < 0.5 ? 1.0 : Uniform(rng, 0.25, 2);
      l.linear_attenuation = Uniform(rng, 0, 1) < 0.5 ? 0.0 : Uniform(rng, 0, 1);
      l.quadratic_attenuation = Uniform(rng, 0, 1) < 0.5 ? 0.0 : Uniform(rng, 0, 0.5);
      if (kind > 0.65) {
        double d[3];
        RandomUnit(rng, d);
        l.spot_direction = {d[0], d[1], d[2]};
        l.spot_cutoff = Uniform(rng, 0, 1) < 0.1 ? 90 : Uniform(rng, 5, 90);
        l.spot_exponent = Uniform(rng, 0, 1) < 0.2 ? 128 : Uniform(rng, 0, 128);
        if (Uniform(rng, 0, 1) < 0.5) {
          // Aim at a vertex, so some vertices fall inside the cone.
          const size_t v = rng() % s.ex.size();
          double a[3] = {s.ex[v] - p[0], s.ey[v] - p[1], s.ez[v] - p[2]};
          const double len = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
          if (len > 0) l.spot_direction = {a[0] / len, a[1] / len, a[2] / len};
        }
      }
    }
  }
  // Grazing normals: perpendicular (to within 1e-9) to the first light's
  // direction at a quarter of the vertices.
  const LightSourceState& l0 = st.lights[0];
  for (size_t v = 0; v < s.ex.size(); v += 4) {
    double L[3];
    for (int k = 0; k < 3; ++k) {
      L[k] = l0.position[3] != 0 ? l0.position[k] / l0.position[3] -
                                       (k == 0 ? s.ex[v] : k == 1 ? s.ey[v] : s.ez[v])
                                 : l0.position[k];
    }
    double n[3] = {s.nx[v], s.ny[v], s.nz[v]};
    const double ll = L[0] * L[0] + L[1] * L[1] + L[2] * L[2];
    if (ll == 0) continue;
    const double t = (n[0] * L[0] + n[1] * L[1] + n[2] * L[2]) / ll;
    for (int k = 0; k < 3; ++k) n[k] -= t * L[k];
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len == 0) continue;
    const double eps = (v % 8 == 0 ? 1e-9 : -1e-9);
    s.nx[v] = (n[0] / len + eps) * normal_length;
    s.ny[v] = n[1] / len * normal_length;
    s.nz[v] = n[2] / len * normal_length;
  }
  return s;
}

struct Outcome {
  bool guaranteed = false;
  double max_lsb = 0;
  uint64_t near_switch = 0;  // vertices within the margin of a switch
  uint64_t other_side = 0;   // of those, decided the other way than GL
  LightingCounts counts;
};

Outcome LightAndCompare(const Scene& s, int colour_bits) {
  ChipConfig config;
  ChipLightingSetup setup;
  BuildChipLightingSetup(s.state, kIdentity, kIdentity, nullptr, colour_bits, &setup);
  std::vector<double> out(4 * s.ex.size());
  const LightingBatch batch{s.ex.data(), s.ey.data(), s.ez.data(), s.nx.data(), s.ny.data(),
                            s.nz.data(), s.color.data(), s.ex.size(), out.data()};
  Outcome o;
  LightFixed(config, setup, batch, &o.counts);
  o.guaranteed = PlanLightingPrecision(setup).guaranteed;
  const double levels = std::ldexp(1.0, colour_bits) - 1;
  for (size_t v = 0; v < s.ex.size(); ++v) {
    const double eye[3] = {s.ex[v], s.ey[v], s.ez[v]};
    const double n[3] = {s.nx[v], s.ny[v], s.nz[v]};
    // The contract: GL's colour, or near a switch either side's
    // (analysis/lighting_reference.h).
    int choices = 1;
    const double e = analysis::ColourErrorLsb(s.state, eye, n, &s.color[4 * v], &out[4 * v],
                                              colour_bits, &choices);
    o.max_lsb = std::max(o.max_lsb, e);
    if (choices > 1) ++o.near_switch;
    double ref[4];
    analysis::LightVertexReference(s.state, eye, n, &s.color[4 * v], ref);
    double strict = 0;
    for (int k = 0; k < 4; ++k) strict = std::max(strict, std::fabs(out[4 * v + k] - ref[k]) * levels);
    if (strict > 1) ++o.other_side;
  }
  return o;
}

struct GuaranteeCase {
  int colour_bits;
  bool normalize;
  double normal_length;  // of the eye-space normals handed to the unit
  const char* name;
};

class LightingGuarantee : public testing::TestWithParam<GuaranteeCase> {};

// >= 1000 guaranteed random sets per case (fixed seed), 16 vertices each.
TEST_P(LightingGuarantee, EveryChannelWithinOneLsb) {
  const GuaranteeCase& c = GetParam();
  std::mt19937_64 rng(20010319 + c.colour_bits);
  int guaranteed = 0, sets = 0;
  double worst = 0;
  LightingCounts total;
  uint64_t near_switch = 0, other_side = 0;
  while (guaranteed < 1000) {
    const Scene s = RandomScene(rng, 16, c.normalize, c.normal_length);
    const Outcome o = LightAndCompare(s, c.colour_bits);
    ++sets;
    total.fallbacks += o.counts.fallbacks;
    total.incremental += o.counts.incremental;
    if (!o.guaranteed) continue;
    ++guaranteed;
    worst = std::max(worst, o.max_lsb);
    near_switch += o.near_switch;
    other_side += o.other_side;
    ASSERT_LE(o.max_lsb, 1.0) << "set " << sets << " with "
                              << s.state.enabled_lights() << " lights";
  }
  std::printf("[ %s ] %d sets (%d guaranteed), worst %.4f LSB, %llu fallbacks, %llu vertices "
              "near a switch (%llu on the other side than GL)\n",
              c.name, sets, guaranteed, worst, (unsigned long long)total.fallbacks,
              (unsigned long long)near_switch, (unsigned long long)other_side);
  // Nearly every set is inside the guarantee's domain (kc >= 1/4 here).
  EXPECT_GE(guaranteed * 10, sets * 9);
}

INSTANTIATE_TEST_SUITE_P(
    Sets, LightingGuarantee,
    testing::Values(GuaranteeCase{8, false, 1.0, "unit_8bit"},
                    GuaranteeCase{8, true, 1.0, "normalize_8bit"},
                    GuaranteeCase{8, true, 3.5, "long_normalize_8bit"},
                    GuaranteeCase{8, false, 0.6, "short_unnormalized_8bit"},
                    GuaranteeCase{5, true, 1.0, "normalize_5bit"},
                    GuaranteeCase{10, false, 1.0, "unit_10bit"}),
    [](const testing::TestParamInfo<GuaranteeCase>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace vpsim

namespace vpsim {
namespace {

// Where the bound cannot be met it says so: a light with kc = 0 that may
// touch the geometry has no attenuation bound, and widths beyond 30 bits are
// capped; both are counted as unguaranteed, not silently lit as if exact.
TEST(LightingPrecisionPlan, UnboundedOrTooWideIsUnguaranteed) {
  ChipLightingSetup s;
  s.enabled = true;
  s.shininess = 128;
  ChipLight l;
  l.position[3] = 1;
  l.diffuse[0] = l.specular[0] = 1;
  s.lights = {l};
  EXPECT_TRUE(PlanLightingPrecision(s).guaranteed);
  // A positional light: the position's error takes half the budget, one
  // bit more on each path (position_lighting_bound.h).
  EXPECT_EQ(PlanLightingPrecision(s).wide, 8 + 6 + 7);  // 128 x S = 2^7
  EXPECT_EQ(PlanLightingPrecision(s).narrow, 8 + 6 + 1);
  ChipLightingSetup directional = s;
  directional.lights[0].position[3] = 0;
  EXPECT_EQ(PlanLightingPrecision(directional).wide, 8 + 5 + 7);
  EXPECT_EQ(PlanLightingPrecision(directional).narrow, 8 + 5 + 1);
  directional.local_viewer = true;
  EXPECT_EQ(PlanLightingPrecision(directional).wide, 8 + 6 + 7);
  s.lights[0].attenuation_bound = 0;
  EXPECT_FALSE(PlanLightingPrecision(s).guaranteed);
  s.lights[0].attenuation_bound = std::ldexp(1.0, 20);
  const LightingPrecision p = PlanLightingPrecision(s);
  EXPECT_FALSE(p.guaranteed);
  EXPECT_EQ(p.wide, kMaxLightingFractionBits);
  // Counted per vertex.
  const double e[1] = {0}, z[1] = {-1}, n[1] = {1};
  double out[4];
  LightingCounts counts;
  LightFixed(ChipConfig(), s, LightingBatch{e, e, z, e, e, n, nullptr, 1, out}, &counts);
  EXPECT_EQ(counts.unguaranteed_vertices, 1u);
}

}  // namespace
}  // namespace vpsim
