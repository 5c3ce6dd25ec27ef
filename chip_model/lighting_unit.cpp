#include "chip_model/lighting_unit.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

#include "core/check.h"

namespace vpsim {
namespace {

__extension__ typedef __int128 i128;

// Lane operations of the fixed sub-steps (counted per vertex, §6.1's
// operations on the datapath): |v|^2 (3 multiply-adds), the table lookup, one
// Newton step (3) and the scaling (3).
constexpr uint64_t kNormalizeOps = 10;
constexpr uint64_t kDotOps = 3;

// §6.1.3: 1/sqrt(x) for x in [1/4, 1], indexed by x rounded to 16 fraction
// bits (the paper's rounding of the dropped bits), computed in floating point
// and stored at 30 fraction bits (values in [1, 2]).
constexpr int kTableIndexBits = 16;
constexpr int kRsqrtBits = 30;

const std::vector<int64_t>& RsqrtTable() {
  static const std::vector<int64_t> table = [] {
    std::vector<int64_t> t((size_t{1} << kTableIndexBits) + 1);
    for (size_t i = size_t{1} << (kTableIndexBits - 2); i < t.size(); ++i) {
      const double x = std::ldexp(double(i), -kTableIndexBits);
      t[i] = std::llround(std::ldexp(1.0 / std::sqrt(x), kRsqrtBits));
    }
    return t;
  }();
  return table;
}

int64_t Quantize(double x, int f) { return std::llround(std::ldexp(x, f)); }

// a * b with the product's extra `f` fraction bits rounded off (half up).
int64_t Mul(int64_t a, int64_t b, int f) {
  const i128 p = i128(a) * b;
  return int64_t((p + (i128(1) << (f - 1))) >> f);
}

int64_t Narrow(int64_t raw, int from, int to) {
  if (from == to) return raw;
  return (raw + (int64_t{1} << (from - to - 1))) >> (from - to);
}

int64_t Dot(const int64_t a[3], const int64_t b[3], int f) {
  const i128 s = i128(a[0]) * b[0] + i128(a[1]) * b[1] + i128(a[2]) * b[2];
  return int64_t((s + (i128(1) << (f - 1))) >> f);
}

// 1/sqrt(x) at kRsqrtBits for x = x32 / 2^32 in [1/4, 1): the table's seed
// and one Newton step y (3 - x y^2) / 2, in integers.
int64_t Rsqrt(uint64_t x32) {
  const uint64_t index =
      (x32 + (uint64_t{1} << (31 - kTableIndexBits))) >> (32 - kTableIndexBits);
  const int64_t y0 = RsqrtTable()[index];
  const i128 y2 = (i128(y0) * y0) >> kRsqrtBits;                 // y^2, 30 bits
  const i128 xy2 = (i128(x32) * y2) >> 32;                       // x y^2, 30 bits
  const i128 three = i128(3) << kRsqrtBits;
  return int64_t((i128(y0) * (three - xy2)) >> (kRsqrtBits + 1));
}

// v / |v| at f fraction bits (v at f bits, any magnitude); zero stays zero.
// *length: |v| in units of the input (v raw / 2^f).
void NormalizeFixed(const int64_t v[3], int f, int64_t out[3], double* length) {
  const i128 s = i128(v[0]) * v[0] + i128(v[1]) * v[1] + i128(v[2]) * v[2];
  if (s == 0) {
    out[0] = out[1] = out[2] = 0;
    if (length != nullptr) *length = 0;
    return;
  }
  const uint64_t hi = uint64_t(s >> 64), lo = uint64_t(s);
  int bits = hi != 0 ? 128 - std::countl_zero(hi) : 64 - std::countl_zero(lo);
  if (bits % 2 != 0) ++bits;  // s = x 2^bits, x in [1/4, 1)
  const uint64_t x32 = bits >= 32 ? uint64_t(s >> (bits - 32)) : uint64_t(s << (32 - bits));
  const int64_t r = Rsqrt(x32);  // 1/sqrt(x) = 2^(bits/2) / sqrt(s)
  // unit = v / sqrt(s) = v r 2^-(bits/2) 2^-kRsqrtBits, kept at f bits.
  const int shift = kRsqrtBits + bits / 2 - f;
  for (int i = 0; i < 3; ++i) {
    const i128 p = i128(v[i]) * r;
    out[i] = shift > 0 ? int64_t((p + (i128(1) << (shift - 1))) >> shift)
                       : int64_t(p << -shift);
  }
  if (length != nullptr) {
    // |v| = sqrt(s) / 2^f = s r 2^-(bits/2 + kRsqrtBits) / 2^f
    *length = std::ldexp(double(s) * double(r), -(bits / 2 + kRsqrtBits + f));
  }
}

// a^s, a at f bits in [0, 1]: repeated squaring for the integer part of s
// (each multiply rounded, §6.1.4), the fractional part from the power table
// (modelled as correctly rounded).
int64_t Power(int64_t a, double s, int f, uint64_t* ops) {
  const int64_t one = int64_t{1} << f;
  if (s == 0) return one;
  uint64_t e = uint64_t(s);
  const double frac = s - double(e);
  int64_t result = one, base = a;
  while (e != 0) {
    if (e & 1) {
      result = Mul(result, base, f);
      ++*ops;
    }
    e >>= 1;
    if (e != 0) {
      base = Mul(base, base, f);
      ++*ops;
    }
  }
  if (frac != 0) {
    const int64_t t = Quantize(std::pow(std::ldexp(double(a), -f), frac), f);
    result = Mul(result, t, f);
    *ops += 2;
  }
  return result;
}

bool AllZero(const double v[3]) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }
double MaxOf(const double v[3]) { return std::max({v[0], v[1], v[2]}); }

int CeilLog2AtLeast1(double w) {
  return w <= 1 ? 0 : int(std::ceil(std::log2(w)));
}

// The exact (double) light vector, for the fallback of a short half vector.
void ExactLightVector(const ChipLight& l, const double e[3], double vp[3]) {
  double d[3];
  for (int i = 0; i < 3; ++i) {
    d[i] = l.position[3] != 0 ? l.position[i] / l.position[3] - e[i] : l.position[i];
  }
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (int i = 0; i < 3; ++i) vp[i] = len > 0 ? d[i] / len : 0;
}

}  // namespace

LightingPrecision PlanLightingPrecision(const ChipLightingSetup& setup) {
  LightingPrecision p;
  const int n = setup.colour_bits;
  // Colour material: the vertex colour (<= 1 per channel) multiplies the
  // light's own colour, so the light's colour bounds the product.
  double wide_weight = 0, narrow_weight = 1;
  const double s = std::max(1.0, setup.shininess);
  for (const ChipLight& l : setup.lights) {
    double a = l.attenuation_bound;
    if (!(a > 0) || !std::isfinite(a)) {
      p.guaranteed = false;
      a = 1;
    }
    const double amb = MaxOf(l.ambient), dif = MaxOf(l.diffuse),
                 spe = MaxOf(l.specular);
    const double spot = l.spot_cutoff == 180 ? 0.0 : std::max(1.0, l.spot_exponent);
    wide_weight += a * (spot * (amb + dif + spe) + s * spe);
    narrow_weight += a * (dif + amb);
  }
  // With a positional light or a local viewer the vertex's position error
  // moves the colour too: it gets 2^-(n+2) of the budget
  // (driver/position_lighting_bound.h) and each path one bit more, 2^-(n+3).
  bool positional = setup.local_viewer;
  for (const ChipLight& l : setup.lights) positional |= l.position[3] != 0;
  const int share = positional ? 6 : 5;
  p.wide = n + share + CeilLog2AtLeast1(wide_weight);
  p.narrow = n + share + CeilLog2AtLeast1(narrow_weight);
  // The wide path holds the normal and light vector the narrow path rounds.
  p.wide = std::max(p.wide, p.narrow);
  if (p.wide > kMaxLightingFractionBits) {
    p.guaranteed = false;
    p.wide = kMaxLightingFractionBits;
    p.narrow = std::min(p.narrow, p.wide);
  }
  return p;
}

void LightFixed(const ChipConfig& config, const ChipLightingSetup& setup,
                const LightingBatch& b, LightingCounts* counts) {
  VPSIM_CHECK(setup.colour_bits >= 1 && setup.colour_bits <= 16);
  const LightingPrecision prec = PlanLightingPrecision(setup);
  const int fw = prec.wide, fn = prec.narrow;
  const int64_t one_w = int64_t{1} << fw;
  const uint64_t levels = (uint64_t{1} << setup.colour_bits) - 1;
  uint64_t narrow_ops = 0, wide_ops = 0, wide32_ops = 0;

  // Per light, once per batch: quantised products, directions, constants.
  struct Prepared {
    int64_t amb[3], dif[3], spe[3];  // amb, dif at fn; spe at fw
    bool has_amb, has_dif, has_spe;
    int64_t dir[3];       // directional: unit VP at fw
    int64_t spot_dir[3];  // unit, at fw
    int64_t cos_cutoff;   // at fw
    bool spot;
    bool constant_att;
    int64_t att_const;    // at fw, when constant_att
    // §6.2 state: the previous vertex's light vector and distance.
    bool prev_exact = false;
    int64_t prev_l[3];
    double prev_d = 0;
  };
  std::vector<Prepared> lights(setup.lights.size());
  const bool cm_amb = setup.color_material & kColorMaterialAmbient;
  const bool cm_dif = setup.color_material & kColorMaterialDiffuse;
  const bool cm_spe = setup.color_material & kColorMaterialSpecular;
  for (size_t i = 0; i < setup.lights.size(); ++i) {
    const ChipLight& l = setup.lights[i];
    Prepared& p = lights[i];
    for (int k = 0; k < 3; ++k) {
      p.amb[k] = Quantize(l.ambient[k], fn);
      p.dif[k] = Quantize(l.diffuse[k], fn);
      p.spe[k] = Quantize(l.specular[k], fw);
    }
    p.has_amb = !AllZero(l.ambient);
    p.has_dif = !AllZero(l.diffuse);
    p.has_spe = !AllZero(l.specular);
    if (l.position[3] == 0) {
      int64_t v[3];
      const double m = std::max({std::fabs(l.position[0]), std::fabs(l.position[1]),
                                 std::fabs(l.position[2])});
      for (int k = 0; k < 3; ++k) v[k] = m > 0 ? Quantize(l.position[k] / m, fw) : 0;
      NormalizeFixed(v, fw, p.dir, nullptr);
    }
    for (int k = 0; k < 3; ++k) p.spot_dir[k] = Quantize(l.spot_direction[k], fw);
    p.spot = l.spot_cutoff != 180;
    p.cos_cutoff = Quantize(std::cos(l.spot_cutoff * M_PI / 180), fw);
    p.constant_att = l.position[3] == 0 ||
                     (l.attenuation[1] == 0 && l.attenuation[2] == 0);
    p.att_const = l.position[3] == 0 ? one_w : Quantize(1 / l.attenuation[0], fw);
  }
  // Scene colour: emission + global ambient x material ambient, at fn.
  int64_t scene_base[3], scene_factor[3];
  for (int k = 0; k < 3; ++k) {
    scene_base[k] = Quantize(setup.scene_base[k], fn);
    scene_factor[k] = Quantize(setup.scene_factor[k], fn);
  }
  const bool has_factor = !AllZero(setup.scene_factor);
  bool black = !has_factor;
  for (const ChipLight& l : setup.lights) {
    black &= AllZero(l.ambient) && AllZero(l.diffuse) && AllZero(l.specular);
  }
  // Eye vector of the non-local viewer: (0, 0, 1).
  const int64_t infinite_eye[3] = {0, 0, one_w};
  // §6.2: the step may replace the light vector's normalisation where
  // ||V||^2 / 2 <= 2^-(fw+1), i.e. ||V||^2 <= 2^-fw.
  const double incremental_limit = std::ldexp(1.0, -fw);

  for (size_t v = 0; v < b.count; ++v) {
    const double eye[3] = {b.ex[v], b.ey[v], b.ez[v]};
    const double* col = b.color != nullptr ? b.color + 4 * v : nullptr;
    const double white[4] = {1, 1, 1, 1};
    if (col == nullptr) col = white;
    double* out = b.out + 4 * v;
    int64_t acc[3];
    for (int k = 0; k < 3; ++k) {
      acc[k] = scene_base[k] << (fw - fn);
      if (has_factor) {
        acc[k] += Mul(scene_factor[k], Quantize(col[k], fn), fn) << (fw - fn);
      }
    }
    narrow_ops += has_factor ? 6 : 3;
    if (black) {
      ++counts->black_vertices;
    } else {
      // The eye-space normal at fw bits (normalised if asked).
      int64_t nw[3] = {Quantize(b.nx[v], fw), Quantize(b.ny[v], fw),
                       Quantize(b.nz[v], fw)};
      if (setup.normalize) {
        int64_t u[3];
        NormalizeFixed(nw, fw, u, nullptr);
        std::copy(u, u + 3, nw);
        wide_ops += kNormalizeOps;
      }
      const int64_t nn[3] = {Narrow(nw[0], fw, fn), Narrow(nw[1], fw, fn),
                             Narrow(nw[2], fw, fn)};
      int64_t local_eye[3];
      if (setup.local_viewer) {
        const double m = std::max({std::fabs(eye[0]), std::fabs(eye[1]), std::fabs(eye[2])});
        int64_t e[3];
        for (int k = 0; k < 3; ++k) e[k] = m > 0 ? Quantize(-eye[k] / m, fw) : 0;
        NormalizeFixed(e, fw, local_eye, nullptr);
        wide_ops += kNormalizeOps;
        wide32_ops += 3;
      }
      const int64_t* view = setup.local_viewer ? local_eye : infinite_eye;
      for (size_t i = 0; i < setup.lights.size(); ++i) {
        const ChipLight& l = setup.lights[i];
        Prepared& p = lights[i];
        ++counts->light_evaluations;
        int64_t lw[3];
        int64_t att = p.att_const;
        if (l.position[3] == 0) {
          std::copy(p.dir, p.dir + 3, lw);
        } else {
          double d[3];
          for (int k = 0; k < 3; ++k) d[k] = l.position[k] / l.position[3] - eye[k];
          double dist = 0;
          bool stepped = false;
          if (p.prev_exact && p.prev_d > 0 && v > 0) {
            // V = (v_{i-1} - v_i) / d_{i-1}: P - v_i = d_{i-1} (L_{i-1} + V).
            // §6.2 adds V's component perpendicular to L_{i-1}: direction
            // error <= ||V||^2 / 2, length error <= ||V||^2 / 2. Only from an
            // exactly normalised L_{i-1}, so errors do not build up.
            const double step[3] = {(b.ex[v - 1] - eye[0]) / p.prev_d,
                                    (b.ey[v - 1] - eye[1]) / p.prev_d,
                                    (b.ez[v - 1] - eye[2]) / p.prev_d};
            const double vv = step[0] * step[0] + step[1] * step[1] + step[2] * step[2];
            if (vv <= incremental_limit) {
              double l1[3], ldotv = 0;
              for (int k = 0; k < 3; ++k) {
                l1[k] = std::ldexp(double(p.prev_l[k]), -fw);
                ldotv += l1[k] * step[k];
              }
              for (int k = 0; k < 3; ++k) {
                lw[k] = p.prev_l[k] + Quantize(step[k] - l1[k] * ldotv, fw);
              }
              dist = p.prev_d * std::sqrt(std::max(0.0, 1 + 2 * ldotv + vv));
              wide_ops += 6;
              wide32_ops += 2;
              ++counts->incremental;
              stepped = true;
            }
          }
          if (!stepped) {
            const double m = std::max({std::fabs(d[0]), std::fabs(d[1]), std::fabs(d[2])});
            int exponent = 0;
            if (m > 0) std::frexp(m, &exponent);  // m = f 2^exponent, f in [1/2, 1)
            int64_t q[3];
            for (int k = 0; k < 3; ++k) q[k] = Quantize(std::ldexp(d[k], -exponent), fw);
            double len = 0;
            NormalizeFixed(q, fw, lw, &len);
            dist = std::ldexp(len, exponent);
            wide32_ops += 3;  // P - V in eye space
            wide_ops += kNormalizeOps;
          }
          p.prev_exact = !stepped;
          std::copy(lw, lw + 3, p.prev_l);
          p.prev_d = dist;
          if (!p.constant_att) {
            // The reciprocal unit: kc + kl d + kq d^2 and 1/x.
            att = Quantize(1 / (l.attenuation[0] + l.attenuation[1] * dist +
                                l.attenuation[2] * dist * dist),
                           fw);
            wide32_ops += 3;
          }
        }
        // Spotlight (cutoff 180: no test, no cost).
        int64_t spot = one_w;
        if (!p.spot) {
          ++counts->skipped_spot_tests;
        } else {
          const int64_t neg[3] = {-lw[0], -lw[1], -lw[2]};
          const int64_t c = Dot(neg, p.spot_dir, fw);
          wide_ops += kDotOps + 1;
          // The cone's edge is decided on the chip's own cosine: within its
          // error (4 wide LSB, header, plus the inputs') of the edge, the
          // exact cosine is within LightingBranchMargin of it and the
          // contract takes either side (analysis/lighting_reference.h).
          if (c < p.cos_cutoff) {
            spot = 0;
          } else {
            spot = Power(std::max<int64_t>(c, 0), l.spot_exponent, fw, &wide_ops);
          }
        }
        if (spot == 0) continue;  // outside the cone: nothing more to light
        // Diffuse on the narrow path.
        const int64_t ln[3] = {Narrow(lw[0], fw, fn), Narrow(lw[1], fw, fn),
                               Narrow(lw[2], fw, fn)};
        const int64_t ndotl = std::max<int64_t>(Dot(nn, ln, fn), 0);
        narrow_ops += kDotOps + 1;
        int64_t term[3] = {0, 0, 0};
        if (p.has_amb) {
          for (int k = 0; k < 3; ++k) {
            const int64_t a = cm_amb ? Mul(p.amb[k], Quantize(col[k], fn), fn) : p.amb[k];
            term[k] += a << (fw - fn);
          }
          narrow_ops += cm_amb ? 6 : 3;
        } else {
          ++counts->skipped_terms;
        }
        if (p.has_dif) {
          for (int k = 0; k < 3; ++k) {
            const int64_t d = cm_dif ? Mul(p.dif[k], Quantize(col[k], fn), fn) : p.dif[k];
            term[k] += Mul(d, ndotl, fn) << (fw - fn);
          }
          narrow_ops += cm_dif ? 6 : 3;
        } else {
          ++counts->skipped_terms;
        }
        if (p.has_spe) {
          // GL's f_i: specular only where N.L > 0, decided on the chip's
          // N.L as the spot edge above (either side is the contract within
          // LightingBranchMargin of the switch).
          const int64_t ndotl_w = Dot(nw, lw, fw);
          wide_ops += kDotOps;
          if (ndotl_w > 0) {
            int64_t h[3] = {lw[0] + view[0], lw[1] + view[1], lw[2] + view[2]};
            wide_ops += 3;
            const i128 h2 = i128(h[0]) * h[0] + i128(h[1]) * h[1] + i128(h[2]) * h[2];
            int64_t ndoth;
            if (h2 < (i128(one_w) * one_w) / 4) {
              // |h| < 1/2: normalising would double the error; exact instead.
              double vp[3], hv[3];
              ExactLightVector(l, eye, vp);
              double ev[3] = {0, 0, 1};
              if (setup.local_viewer) {
                const double len = std::sqrt(eye[0] * eye[0] + eye[1] * eye[1] + eye[2] * eye[2]);
                for (int k = 0; k < 3; ++k) ev[k] = len > 0 ? -eye[k] / len : 0;
              }
              for (int k = 0; k < 3; ++k) hv[k] = vp[k] + ev[k];
              const double hl = std::sqrt(hv[0] * hv[0] + hv[1] * hv[1] + hv[2] * hv[2]);
              double nv[3] = {b.nx[v], b.ny[v], b.nz[v]};
              if (setup.normalize) {
                const double nl = std::sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
                for (double& x : nv) x = nl > 0 ? x / nl : 0;
              }
              const double nh = hl > 0 ? (nv[0] * hv[0] + nv[1] * hv[1] + nv[2] * hv[2]) / hl : 0;
              ndoth = hl > 0 ? Quantize(std::max(nh, 0.0), fw) : -1;
              ++counts->fallbacks;
            } else {
              int64_t hu[3];
              NormalizeFixed(h, fw, hu, nullptr);
              ndoth = std::max<int64_t>(Dot(nw, hu, fw), 0);
              wide_ops += kNormalizeOps + kDotOps;
            }
            if (ndoth >= 0) {
              const int64_t pw = Power(ndoth, setup.shininess, fw, &wide_ops);
              for (int k = 0; k < 3; ++k) {
                const int64_t sp = cm_spe ? Mul(p.spe[k], Quantize(col[k], fw), fw) : p.spe[k];
                term[k] += Mul(sp, pw, fw);
              }
              wide_ops += cm_spe ? 6 : 3;
            }
          }
        } else {
          ++counts->skipped_terms;
        }
        for (int k = 0; k < 3; ++k) {
          int64_t t = term[k];
          if (p.spot) t = Mul(t, spot, fw);
          if (att != one_w) t = Mul(t, att, fw);
          acc[k] += t;
        }
        wide_ops += 3 + (p.spot ? 3 : 0) + (att != one_w ? 3 : 0);
      }
    }
    for (int k = 0; k < 3; ++k) {
      const int64_t c = std::clamp<int64_t>(acc[k], 0, one_w);
      const uint64_t q = uint64_t((i128(c) * levels + (i128(1) << (fw - 1))) >> fw);
      out[k] = double(q) / double(levels);
    }
    const double alpha = std::clamp(setup.alpha_from_color ? col[3] : setup.alpha, 0.0, 1.0);
    out[3] = double(std::llround(alpha * double(levels))) / double(levels);
    narrow_ops += 4;
  }
  counts->lit_vertices += b.count;
  if (!prec.guaranteed) counts->unguaranteed_vertices += b.count;
  counts->narrow_ops += narrow_ops;
  counts->wide_ops += wide_ops;
  counts->wide32_ops += wide32_ops;
  counts->packing += PackOperations(config, prec.narrow_operand_bits(), narrow_ops);
  counts->packing += PackOperations(config, prec.wide_operand_bits(), wide_ops);
  counts->packing += PackOperations(config, 32, wide32_ops);
  counts->baseline_packing +=
      PackOperations(config, 32, narrow_ops + wide_ops + wide32_ops);
}

void LightFloat(const ChipConfig& config, const ChipLightingSetup& setup,
                const LightingBatch& b, LightingCounts* counts) {
  uint64_t ops = 0;
  auto unit = [](float v[3]) {
    const float len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; ++k) v[k] = len > 0 ? v[k] / len : 0.0f;
    return len;
  };
  for (size_t v = 0; v < b.count; ++v) {
    const float eye[3] = {float(b.ex[v]), float(b.ey[v]), float(b.ez[v])};
    float n[3] = {float(b.nx[v]), float(b.ny[v]), float(b.nz[v])};
    const double* cd = b.color != nullptr ? b.color + 4 * v : nullptr;
    const float col[4] = {cd ? float(cd[0]) : 1.0f, cd ? float(cd[1]) : 1.0f,
                          cd ? float(cd[2]) : 1.0f, cd ? float(cd[3]) : 1.0f};
    if (setup.normalize) {
      unit(n);
      ops += kNormalizeOps;
    }
    float c[3];
    for (int k = 0; k < 3; ++k) {
      c[k] = float(setup.scene_base[k]) + float(setup.scene_factor[k]) * col[k];
    }
    ops += 6;
    float view[3] = {0, 0, 1};
    if (setup.local_viewer) {
      for (int k = 0; k < 3; ++k) view[k] = -eye[k];
      unit(view);
      ops += kNormalizeOps;
    }
    for (const ChipLight& l : setup.lights) {
      ++counts->light_evaluations;
      float vp[3];
      float att = 1;
      if (l.position[3] == 0) {
        for (int k = 0; k < 3; ++k) vp[k] = float(l.position[k]);
        unit(vp);
      } else {
        const float w = float(l.position[3]);
        for (int k = 0; k < 3; ++k) vp[k] = float(l.position[k]) / w - eye[k];
        const float d = unit(vp);
        att = 1.0f / (float(l.attenuation[0]) + float(l.attenuation[1]) * d +
                      float(l.attenuation[2]) * d * d);
        ops += 3 + kNormalizeOps + 3;
      }
      float spot = 1;
      if (l.spot_cutoff != 180) {
        const float cs = -(vp[0] * float(l.spot_direction[0]) +
                           vp[1] * float(l.spot_direction[1]) +
                           vp[2] * float(l.spot_direction[2]));
        spot = cs < float(std::cos(l.spot_cutoff * M_PI / 180))
                   ? 0.0f
                   : std::pow(std::max(cs, 0.0f), float(l.spot_exponent));
        ops += kDotOps + 8;
      }
      const float ndotl = std::max(n[0] * vp[0] + n[1] * vp[1] + n[2] * vp[2], 0.0f);
      float spec = 0;
      if (ndotl > 0) {
        float h[3] = {vp[0] + view[0], vp[1] + view[1], vp[2] + view[2]};
        const float hl = unit(h);
        spec = hl > 0 ? std::pow(std::max(n[0] * h[0] + n[1] * h[1] + n[2] * h[2], 0.0f),
                                 float(setup.shininess))
                      : 0.0f;
        ops += 3 + kNormalizeOps + kDotOps + 8;
      }
      ops += kDotOps + 12;
      const bool cm_amb = setup.color_material & kColorMaterialAmbient;
      const bool cm_dif = setup.color_material & kColorMaterialDiffuse;
      const bool cm_spe = setup.color_material & kColorMaterialSpecular;
      for (int k = 0; k < 3; ++k) {
        const float a = float(l.ambient[k]) * (cm_amb ? col[k] : 1.0f);
        const float d = float(l.diffuse[k]) * (cm_dif ? col[k] : 1.0f);
        const float s = float(l.specular[k]) * (cm_spe ? col[k] : 1.0f);
        c[k] += att * spot * (a + ndotl * d + spec * s);
      }
    }
    double* out = b.out + 4 * v;
    for (int k = 0; k < 3; ++k) out[k] = std::clamp(c[k], 0.0f, 1.0f);
    out[3] = std::clamp(setup.alpha_from_color ? col[3] : float(setup.alpha), 0.0f, 1.0f);
  }
  counts->lit_vertices += b.count;
  counts->wide32_ops += ops;
  counts->packing += PackOperations(config, 32, ops);
  counts->baseline_packing += PackOperations(config, 32, ops);
}

}  // namespace vpsim
