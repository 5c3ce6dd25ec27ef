// Tests of driver/precision.h: the §4.3 screen bits, the projection's depth
// planes, the §3.5 formula on the paper's own examples, the chip's bound
// (monotone in the tolerance, minimal), and THE GUARANTEE: quantised with the
// driver's rule at PlanUniform's bits and run through the chip's transform
// and clip/divide/viewport units, every vertex the chip keeps lands within
// the tolerance (and within BoundErrorPx) of its exact window position,
// computed in long double from the unquantised float positions, over
// thousands of random views of three point sets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "chip_model/clip_divide_unit.h"
#include "chip_model/transform_unit.h"
#include "core/fixed_point.h"
#include "driver/bounding_cube.h"
#include "driver/precision.h"
#include "tests/driver/test_matrices.h"

namespace vpsim {
namespace {

using testing_matrices::Frustum;
using testing_matrices::Mat;
using testing_matrices::Translate;
using testing_matrices::operator*;

constexpr double kPi = std::numbers::pi;

// ------------------------------------------------ column-major matrices --

// glOrtho.
Mat Ortho(double l, double r, double b, double t, double n, double f) {
  Mat p;
  p.m[0] = 2 / (r - l);
  p.m[5] = 2 / (t - b);
  p.m[10] = -2 / (f - n);
  p.m[12] = -(r + l) / (r - l);
  p.m[13] = -(t + b) / (t - b);
  p.m[14] = -(f + n) / (f - n);
  return p;
}

Mat Scale(double x, double y, double z) {
  Mat s;
  s.m[0] = x;
  s.m[5] = y;
  s.m[10] = z;
  return s;
}


// Rotation by `angle` about the unit axis (x, y, z) (glRotate).
Mat Rotate(double angle, double x, double y, double z) {
  const double c = std::cos(angle), s = std::sin(angle), k = 1 - c;
  Mat r;
  r.m[0] = x * x * k + c;
  r.m[1] = y * x * k + z * s;
  r.m[2] = x * z * k - y * s;
  r.m[4] = x * y * k - z * s;
  r.m[5] = y * y * k + c;
  r.m[6] = y * z * k + x * s;
  r.m[8] = x * z * k + y * s;
  r.m[9] = y * z * k - x * s;
  r.m[10] = z * z * k + c;
  return r;
}

void Normalize(double v[3]) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int i = 0; i < 3; ++i) v[i] /= n;
}

void Cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

// gluLookAt.
Mat LookAt(const double eye[3], const double target[3], const double up_in[3]) {
  double f[3] = {target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]};
  Normalize(f);
  double up[3] = {up_in[0], up_in[1], up_in[2]};
  double s[3], u[3];
  Cross(f, up, s);
  Normalize(s);
  Cross(s, f, u);
  Mat v;
  v.m[0] = s[0];
  v.m[4] = s[1];
  v.m[8] = s[2];
  v.m[1] = u[0];
  v.m[5] = u[1];
  v.m[9] = u[2];
  v.m[2] = -f[0];
  v.m[6] = -f[1];
  v.m[10] = -f[2];
  return v * Translate(-eye[0], -eye[1], -eye[2]);
}

// --------------------------------------------------------- unit tests --

TEST(ScreenBits, WindowSizeAndSubPixelBits) {
  EXPECT_EQ(ScreenBits(1024, 1024, 1.0), 10);
  EXPECT_EQ(ScreenBits(1000, 1000, 1.0), 10);
  EXPECT_EQ(ScreenBits(1025, 1025, 1.0), 11);
  EXPECT_EQ(ScreenBits(640, 1025, 1.0), 11);  // the larger dimension
  EXPECT_EQ(ScreenBits(1025, 2, 1.0), 11);
  EXPECT_EQ(ScreenBits(1, 1, 1.0), 0);
  EXPECT_EQ(ScreenBits(2, 1, 1.0), 1);
  // ceil(log2(1 / tolerance)) more below a pixel, none above.
  EXPECT_EQ(ScreenBits(1024, 1024, 0.25), 12);
  EXPECT_EQ(ScreenBits(1024, 1024, 0.3), 12);
  EXPECT_EQ(ScreenBits(1024, 1024, 0.5), 11);
  EXPECT_EQ(ScreenBits(1024, 1024, 0.0625), 14);  // the paper's 4 sub-pixel bits
  EXPECT_EQ(ScreenBits(1024, 1024, 1.5), 10);
  EXPECT_EQ(ScreenBits(1024, 1024, 4.0), 10);
}

TEST(ProjectionPlanes, RecoversNearAndFarOfGlFrustum) {
  for (double n : {0.01, 0.1, 1.0, 3.5, 100.0}) {
    for (double ratio : {2.0, 10.0, 1000.0, 1e4}) {
      const double f = n * ratio;
      for (double skew : {0.0, 0.3}) {
        const Mat p = Frustum(-n * (0.7 + skew), n * 0.7, -n * 0.4, n * (0.4 + skew), n, f);
        const DepthPlanes planes = ProjectionPlanes(p.m);
        EXPECT_TRUE(planes.perspective);
        EXPECT_NEAR(planes.near_distance, n, 1e-12 * f);
        EXPECT_NEAR(planes.far_distance, f, 1e-12 * f);
      }
    }
  }
  const DepthPlanes ortho = ProjectionPlanes(Ortho(-1, 1, -1, 1, 0.5, 20).m);
  EXPECT_FALSE(ortho.perspective);
  EXPECT_EQ(ortho.near_distance, 1.0);
  EXPECT_EQ(ortho.far_distance, 1.0);
}

TEST(PaperBits, ExamplesFromSection3_5) {
  // "n = 10 for pixel level accuracy; ... half way across the view-volume,
  // we shall need 15 bits": m = 10 + 3 + ceil(log2(1 + 2)).
  EXPECT_EQ(PaperBits(10, 2.0, 1.0), 15);
  EXPECT_EQ(PaperBits(10, 1.0, 0.5), 15);
  // "four bits of sub-pixel accuracy ... 19 bits".
  EXPECT_EQ(PaperBits(14, 2.0, 1.0), 19);
  // The ceiling at its boundaries: 1 + far/d = 4 exactly -> 2, above -> 3.
  EXPECT_EQ(PaperBits(10, 3.0, 1.0), 15);
  EXPECT_EQ(PaperBits(10, 3.0001, 1.0), 16);
  EXPECT_EQ(PaperBits(10, 1.0, 1.0), 14);  // the vertex at the far plane
  EXPECT_EQ(PaperBits(10, 1000.0, 1.0), 23);  // ceil(log2 1001) = 10
}

TEST(CubeClipDepth, CornersBoundW) {
  // w = 2 x - y + 0.5 z + 4 over [-1, 1]^3: 0.5 .. 7.5.
  double m[16] = {};
  m[3] = 2;
  m[7] = -1;
  m[11] = 0.5;
  m[15] = 4;
  const CubeDepth d = CubeClipDepth(m);
  EXPECT_EQ(d.w_min, 0.5);
  EXPECT_EQ(d.w_max, 7.5);
}

// A clip_from_normalized of a perspective view of a unit-ish object.
Mat SampleTransform(std::mt19937_64& rng, Mat* projection) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double fov = (2 + 100 * u(rng)) * kPi / 180;
  const double n = 0.1 + u(rng), f = n * (2 + 1000 * u(rng));
  const double t = n * std::tan(fov / 2);
  *projection = Frustum(-t * 1.3, t * 1.3, -t, t, n, f);
  const double axis[3] = {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
  double a[3] = {axis[0], axis[1], axis[2]};
  Normalize(a);
  return *projection * Translate(0.2 * u(rng), -0.1, -(n + 1.5 + 20 * u(rng))) *
         Rotate(6 * u(rng), a[0], a[1], a[2]) *
         Scale(0.5 + u(rng), 0.5 + u(rng), 0.5 + u(rng));
}

TEST(BoundBits, MonotoneInToleranceAndMinimal) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    Mat p;
    const Mat m = SampleTransform(rng, &p);
    const Viewport vp{0, 0, 64 + int(rng() % 4000), 64 + int(rng() % 4000), 0, 1};
    const double nearest = std::max(CubeClipDepth(m.m).w_min,
                                    ProjectionPlanes(p.m).near_distance);
    // The bound decreases with n.
    double previous = INFINITY;
    for (int bits = 2; bits <= 32; ++bits) {
      const double e = BoundErrorPx(m.m, vp, bits, nearest);
      EXPECT_LE(e, previous) << bits;
      previous = e;
    }
    int previous_bits = 34;
    for (double tol = 1.0 / 64; tol <= 64; tol *= 1.25) {
      const int bits = BoundBits(m.m, vp, tol, nearest);
      EXPECT_LE(bits, previous_bits) << tol;
      previous_bits = bits;
      if (bits <= 32) {
        EXPECT_LE(BoundErrorPx(m.m, vp, bits, nearest), tol);
      }
      if (bits > 2 && bits <= 33) {
        EXPECT_GT(BoundErrorPx(m.m, vp, bits - 1, nearest), tol);
      }
    }
  }
}

TEST(PlanUniform, FieldsAreConsistent) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 300; ++trial) {
    Mat p;
    const Mat m = SampleTransform(rng, &p);
    const Viewport vp{0, 0, 64 + int(rng() % 4000), 64 + int(rng() % 4000), 0, 1};
    const double tol = std::exp2(-4 + 6 * double(rng() % 1000) / 1000);
    const UniformPlan plan = PlanUniform(p.m, m.m, vp, tol);
    EXPECT_EQ(plan.screen_bits, ScreenBits(vp.width, vp.height, tol));
    EXPECT_EQ(plan.bound_bits,
              BoundBits(m.m, vp, tol, plan.nearest_distance));
    EXPECT_EQ(plan.reachable, plan.bound_bits <= 32);
    const int needed = std::max(plan.paper_bits, std::min(plan.bound_bits, 32));
    EXPECT_EQ(plan.bits, std::min(needed, 32));
    EXPECT_EQ(plan.guard_bits, std::max(0, needed - plan.paper_bits));
    EXPECT_GE(plan.bits, 2);
    const double near = ProjectionPlanes(p.m).near_distance;
    EXPECT_EQ(plan.nearest_distance, std::max(CubeClipDepth(m.m).w_min, near));
    EXPECT_EQ(plan.paper_bits_far_plane,
              PaperBits(plan.screen_bits, ProjectionPlanes(p.m).far_distance,
                        plan.nearest_distance));
  }
}

// ------------------------------------------------------ THE GUARANTEE --

struct PointSet {
  std::string name;
  std::vector<float> xyz;
};

std::vector<PointSet> PointSets() {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr int kPoints = 240;
  std::vector<PointSet> sets(3);
  sets[0].name = "random_box";
  sets[1].name = "sphere_shell";
  sets[2].name = "thin_slab";
  for (int i = 0; i < kPoints; ++i) {
    // An off-origin box of unequal sides.
    sets[0].xyz.insert(sets[0].xyz.end(),
                       {float(3 + 1.7 * u(rng)), float(-2 + 0.6 * u(rng)),
                        float(0.5 + 1.1 * u(rng))});
    double d[3] = {u(rng), u(rng), u(rng)};
    Normalize(d);
    const double r = 2.5 * (1 + 0.01 * u(rng));
    sets[1].xyz.insert(sets[1].xyz.end(),
                       {float(r * d[0]), float(r * d[1]), float(r * d[2])});
    sets[2].xyz.insert(sets[2].xyz.end(),
                       {float(40 * u(rng)), float(-7 + 25 * u(rng)),
                        float(1e-3 * u(rng))});
  }
  return sets;
}

struct View {
  Mat projection, modelview;
  Viewport vp;
  double tolerance = 1;
  int kind = 0;
};

const char* const kKinds[] = {"far", "close", "near_plane", "off_centre",
                              "partly_outside", "orthographic"};

View RandomView(std::mt19937_64& rng, const BoundingCube& cube) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  View v;
  v.kind = int(rng() % 6);
  // Object to world: non-uniform scale and a rotation about the cube centre.
  double axis[3] = {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
  Normalize(axis);
  const double s[3] = {std::exp2(3 * u(rng) - 1.5), std::exp2(3 * u(rng) - 1.5),
                       std::exp2(3 * u(rng) - 1.5)};
  const Mat model = Rotate(2 * kPi * u(rng), axis[0], axis[1], axis[2]) *
                    Scale(s[0], s[1], s[2]) *
                    Translate(-cube.center[0], -cube.center[1], -cube.center[2]);
  const double radius =
      std::sqrt(3.0) * cube.half_extent * std::max({s[0], s[1], s[2]});
  // Camera.
  double dir[3] = {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
  Normalize(dir);
  double distance = radius * (2 + 8 * u(rng));
  double target[3] = {0, 0, 0};
  switch (v.kind) {
    case 0: distance = radius * (5 + 200 * u(rng)); break;      // far
    case 1: distance = radius * (0.2 + 1.3 * u(rng)); break;    // close
    case 3:                                                     // off-centre
    case 4:                                                     // partly out
      for (double& t : target) t = radius * (v.kind == 3 ? 1 : 2.5) * (u(rng) - 0.5);
      break;
    default: break;
  }
  const double eye[3] = {distance * dir[0], distance * dir[1], distance * dir[2]};
  double up[3] = {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
  v.modelview = LookAt(eye, target, up) * model;
  // Projection: narrow to wide fields of view, far/near 2 .. 10^4.
  const double fov = (u(rng) < 0.25 ? 1 + 9 * u(rng) : 20 + 100 * u(rng)) * kPi / 180;
  double near = distance * std::exp2(-7 + 6.5 * u(rng));
  if (v.kind == 2) near = std::max(distance * 1e-3, distance + radius * (1.6 * u(rng) - 0.8));
  const double ratio = std::pow(10.0, std::log10(2.0) + (4 - std::log10(2.0)) * u(rng));
  const double far = near * ratio;
  v.vp.width = 64 + int(rng() % 4033);
  v.vp.height = 64 + int(rng() % 4033);
  v.vp.x = int(rng() % 101) - 50;
  v.vp.y = int(rng() % 101) - 50;
  v.vp.depth_near = 0;
  v.vp.depth_far = 1;
  const double aspect = double(v.vp.width) / v.vp.height;
  const double top = near * std::tan(fov / 2), right = top * aspect;
  const double skew = rng() % 3 == 0 ? 0.3 * (u(rng) - 0.5) : 0.0;
  if (v.kind == 5) {
    const double half = radius * (0.3 + 1.5 * u(rng));
    v.projection = Ortho(-half * aspect, half * aspect, -half, half,
                         distance - 2 * radius, distance + 2 * radius);
  } else {
    v.projection = Frustum(-right * (1 + skew), right * (1 - skew), -top, top, near, far);
  }
  v.tolerance = std::exp2(-4 + 6 * u(rng));  // 1/16 .. 4 px
  return v;
}

struct Tally {
  int views = 0, views_with_kept = 0, unreachable = 0, guarded = 0;
  int paper_violations = 0;
  long kept = 0, violations = 0, bound_violations = 0;
  double worst_error_over_bound = 0, worst_error_over_tolerance = 0;
  // The same at the chip bound's own bits (below the plan's when §3.5 asks
  // for more): the bound alone must still hold, and this is its tightness.
  int bound_only_views = 0;
  double worst_error_over_bound_at_bound_bits = 0;
  double mean_bits = 0;
  std::string paper_example;
};

// The chip's window positions for the points at `bits`, quantised as the
// driver does (driver.cpp: raw = round((p - c) (2^(n-1) - 1) / h)).
void ChipWindow(const PointSet& set, const BoundingCube& cube,
                const double transform[16], const Viewport& vp, int bits,
                std::vector<double>* x, std::vector<double>* y,
                std::vector<uint8_t>* clipped) {
  const size_t count = set.xyz.size() / 3;
  std::vector<int32_t> q[3];
  for (auto& a : q) a.resize(count);
  const double scale = (std::ldexp(1.0, bits - 1) - 1.0) / cube.half_extent;
  for (size_t i = 0; i < count; ++i) {
    for (int a = 0; a < 3; ++a) {
      const int64_t raw =
          RoundHalfAway((double(set.xyz[3 * i + size_t(a)]) - cube.center[a]) * scale);
      ASSERT_LE(std::abs(raw), MaxRaw(bits));
      q[a][i] = int32_t(raw);
    }
  }
  const FixedTransform t = QuantizeTransform(transform, bits);
  std::vector<int64_t> c[4];
  for (auto& a : c) a.resize(count);
  const int64_t largest =
      TransformFixed(t, count, q[0].data(), q[1].data(), q[2].data(),
                     {c[0].data(), c[1].data(), c[2].data(), c[3].data()});
  ASSERT_TRUE(FitsSigned(largest, kClipRawBits));
  std::vector<double> z(count), w(count);
  x->resize(count);
  y->resize(count);
  clipped->resize(count);
  ClipDivideViewportFixed(t, vp, count,
                          {c[0].data(), c[1].data(), c[2].data(), c[3].data()},
                          {x->data(), y->data(), z.data(), w.data(), clipped->data()});
}

void CheckViews(const PointSet& set, int views, uint64_t seed, Tally* tally) {
  std::mt19937_64 rng(seed);
  const size_t count = set.xyz.size() / 3;
  BoundingCube cube;
  ASSERT_TRUE(ComputeBoundingCube(set.xyz.data(), 3, count, &cube).ok());
  double object_from_normalized[16];
  cube.ObjectFromNormalized(object_from_normalized);
  Mat on;
  std::copy(object_from_normalized, object_from_normalized + 16, on.m);
  std::vector<double> x, y;
  std::vector<uint8_t> clipped;
  for (int view = 0; view < views; ++view) {
    const View v = RandomView(rng, cube);
    // As the driver: P * MV, then the bounding-cube normalisation.
    const Mat transform = (v.projection * v.modelview) * on;
    const UniformPlan plan =
        PlanUniform(v.projection.m, transform.m, v.vp, v.tolerance);
    ++tally->views;
    if (!plan.reachable) {
      ++tally->unreachable;
      continue;
    }
    tally->mean_bits += plan.bits;
    if (plan.guard_bits > 0) ++tally->guarded;
    // The exact clip coordinates, long double, from the float positions.
    long double pmv[16];
    for (int col = 0; col < 4; ++col) {
      for (int row = 0; row < 4; ++row) {
        long double sum = 0;
        for (int k = 0; k < 4; ++k) {
          sum += (long double)v.projection.m[k * 4 + row] * v.modelview.m[col * 4 + k];
        }
        pmv[col * 4 + row] = sum;
      }
    }
    auto exact_window = [&](size_t i, long double* wx, long double* wy) {
      const long double p[3] = {set.xyz[3 * i], set.xyz[3 * i + 1],
                                set.xyz[3 * i + 2]};
      long double c[4];
      for (int row = 0; row < 4; ++row) {
        c[row] = pmv[row] * p[0] + pmv[4 + row] * p[1] + pmv[8 + row] * p[2] +
                 pmv[12 + row];
      }
      *wx = v.vp.x + 0.5L * v.vp.width * (1 + c[0] / c[3]);
      *wy = v.vp.y + 0.5L * v.vp.height * (1 + c[1] / c[3]);
      return c[3];
    };
    const double bound =
        BoundErrorPx(transform.m, v.vp, plan.bits, plan.nearest_distance);
    ChipWindow(set, cube, transform.m, v.vp, plan.bits, &x, &y, &clipped);
    bool any_kept = false;
    for (size_t i = 0; i < count; ++i) {
      if (clipped[i]) continue;
      any_kept = true;
      ++tally->kept;
      long double wx, wy;
      const long double w = exact_window(i, &wx, &wy);
      const double error = double(std::hypot((long double)x[i] - wx,
                                             (long double)y[i] - wy));
      if (!(w > 0) || !(error <= v.tolerance)) {
        ++tally->violations;
        ADD_FAILURE() << set.name << " view " << view << " (" << kKinds[v.kind]
                      << ") vertex " << i << ": error " << error
                      << " px > tolerance " << v.tolerance << " at "
                      << plan.bits << " bits";
      }
      if (!(error <= bound)) {
        ++tally->bound_violations;
        ADD_FAILURE() << set.name << " view " << view << ": error " << error
                      << " px > BoundErrorPx " << bound;
      }
      tally->worst_error_over_bound =
          std::max(tally->worst_error_over_bound, error / bound);
      tally->worst_error_over_tolerance =
          std::max(tally->worst_error_over_tolerance, error / v.tolerance);
    }
    tally->views_with_kept += any_kept;
    if (plan.bound_bits < plan.bits && plan.bound_bits >= 2) {
      ++tally->bound_only_views;
      const int n = plan.bound_bits;
      const double bound_n =
          BoundErrorPx(transform.m, v.vp, n, plan.nearest_distance);
      EXPECT_LE(bound_n, v.tolerance);
      ChipWindow(set, cube, transform.m, v.vp, n, &x, &y, &clipped);
      for (size_t i = 0; i < count; ++i) {
        if (clipped[i]) continue;
        long double wx, wy;
        exact_window(i, &wx, &wy);
        const double error = double(std::hypot((long double)x[i] - wx,
                                               (long double)y[i] - wy));
        if (!(error <= bound_n)) {
          ++tally->bound_violations;
          ADD_FAILURE() << set.name << " view " << view << " at the bound's "
                        << n << " bits: error " << error
                        << " px > BoundErrorPx " << bound_n;
        }
        tally->worst_error_over_bound_at_bound_bits =
            std::max(tally->worst_error_over_bound_at_bound_bits, error / bound_n);
      }
    }
    // Would §3.5 alone have kept the tolerance?
    if (plan.guard_bits > 0 && plan.paper_bits >= 2) {
      ChipWindow(set, cube, transform.m, v.vp, plan.paper_bits, &x, &y, &clipped);
      double worst = 0;
      for (size_t i = 0; i < count; ++i) {
        if (clipped[i]) continue;
        long double wx, wy;
        exact_window(i, &wx, &wy);
        worst = std::max(worst, double(std::hypot((long double)x[i] - wx,
                                                  (long double)y[i] - wy)));
      }
      if (worst > v.tolerance) {
        ++tally->paper_violations;
        if (tally->paper_example.empty()) {
          char text[400];
          std::snprintf(text, sizeof text,
                        "%s view %d (%s), viewport %dx%d, tolerance %.3g px: "
                        "§3.5 gives %d bits (screen %d), error %.3g px; the "
                        "bound asks %d bits (guard %d)",
                        set.name.c_str(), view, kKinds[v.kind], v.vp.width,
                        v.vp.height, v.tolerance, plan.paper_bits,
                        plan.screen_bits, worst, plan.bound_bits,
                        plan.guard_bits);
          tally->paper_example = text;
        }
      }
    }
  }
}

TEST(PrecisionGuarantee, EveryKeptVertexIsWithinTolerance) {
  constexpr int kViewsPerSet = 1200;
  int total_views = 0, total_guarded = 0, total_paper_violations = 0;
  for (const PointSet& set : PointSets()) {
    Tally tally;
    CheckViews(set, kViewsPerSet, 7 + set.name.size(), &tally);
    EXPECT_EQ(tally.violations, 0) << set.name;
    EXPECT_EQ(tally.bound_violations, 0) << set.name;
    // The views exercise what they should: most keep vertices.
    EXPECT_GT(tally.views_with_kept, kViewsPerSet / 2) << set.name;
    const int reachable = tally.views - tally.unreachable;
    std::printf(
        "[ guarantee] %-12s views %d (unreachable %d, with kept vertices %d), "
        "kept %ld, mean bits %.2f, violations %ld; worst error / bound %.3f, "
        "worst error / tolerance %.3f; guarded %d, of which §3.5 alone "
        "violated %d; at the bound's own bits (%d views) worst error / bound "
        "%.3f\n",
        set.name.c_str(), tally.views, tally.unreachable, tally.views_with_kept,
        tally.kept, reachable > 0 ? tally.mean_bits / reachable : 0.0,
        tally.violations, tally.worst_error_over_bound,
        tally.worst_error_over_tolerance, tally.guarded,
        tally.paper_violations, tally.bound_only_views,
        tally.worst_error_over_bound_at_bound_bits);
    if (!tally.paper_example.empty()) {
      std::printf("[ guarantee]   e.g. %s\n", tally.paper_example.c_str());
    }
    RecordProperty(set.name + "_worst_error_over_bound",
                   std::to_string(tally.worst_error_over_bound));
    total_views += tally.views;
    total_guarded += tally.guarded;
    total_paper_violations += tally.paper_violations;
  }
  RecordProperty("guarded_views", total_guarded);
  RecordProperty("paper_alone_violations", total_paper_violations);
  EXPECT_GE(total_views, 3000);
}

// NodeBound, the view-dependent planner's bound (issue 3): for cells of the
// point sets (the whole set, its 8 octants and 64 sub-octants of the cube, as
// octree nodes), at the bits NodeBound asks for the cell at its nearest w,
// every kept vertex lands within ErrorPx and the tolerance of its exact
// window position. Also reports how much tighter than BoundErrorPx it is.
TEST(PrecisionGuarantee, NodeBoundHoldsForEveryCell) {
  constexpr int kViewsPerSet = 500;
  for (const PointSet& set : PointSets()) {
    std::mt19937_64 rng(99 + set.name.size());
    const size_t count = set.xyz.size() / 3;
    BoundingCube cube;
    ASSERT_TRUE(ComputeBoundingCube(set.xyz.data(), 3, count, &cube).ok());
    double object_from_normalized[16];
    cube.ObjectFromNormalized(object_from_normalized);
    Mat on;
    std::copy(object_from_normalized, object_from_normalized + 16, on.m);
    // Cells: level 0, 1 and 2 of the octree over the cube.
    std::vector<std::vector<size_t>> cells;
    for (int level = 0; level <= 2; ++level) {
      const int side = 1 << level;
      std::vector<std::vector<size_t>> at(size_t(side * side * side));
      for (size_t i = 0; i < count; ++i) {
        int key = 0;
        for (int a = 0; a < 3; ++a) {
          const double u = (set.xyz[3 * i + size_t(a)] - cube.center[a]) / cube.half_extent;
          const int k = std::clamp(int((u + 1) * 0.5 * side), 0, side - 1);
          key = key * side + k;
        }
        at[size_t(key)].push_back(i);
      }
      for (auto& c : at) {
        if (!c.empty()) cells.push_back(std::move(c));
      }
    }
    long kept = 0, violations = 0;
    double worst_over_bound = 0, node_bits = 0, uniform_bits = 0;
    int planned = 0;
    std::vector<double> x, y;
    std::vector<uint8_t> clipped;
    for (int view = 0; view < kViewsPerSet; ++view) {
      const View v = RandomView(rng, cube);
      const Mat transform = (v.projection * v.modelview) * on;
      const DepthPlanes planes = ProjectionPlanes(v.projection.m);
      const NodeBound bound(transform.m, v.vp, v.tolerance);
      for (const std::vector<size_t>& cell : cells) {
        PointSet points;
        NormalizedBox box;
        for (int a = 0; a < 3; ++a) {
          box.lo[a] = 2;
          box.hi[a] = -2;
        }
        for (size_t i : cell) {
          for (int a = 0; a < 3; ++a) {
            points.xyz.push_back(set.xyz[3 * i + size_t(a)]);
            // As the octree stores it: float of the normalised coordinate.
            const double u = double(float(
                (double(set.xyz[3 * i + size_t(a)]) - cube.center[a]) / cube.half_extent));
            box.lo[a] = std::min(box.lo[a], std::nextafter(u, -2.0));
            box.hi[a] = std::max(box.hi[a], std::nextafter(u, 2.0));
          }
        }
        double w_min = transform.m[15];
        for (int a = 0; a < 3; ++a) {
          const double c = transform.m[4 * a + 3];
          w_min += std::min(c * box.lo[a], c * box.hi[a]);
        }
        const double nearest =
            planes.perspective ? std::max(w_min, planes.near_distance) : w_min;
        if (!(nearest > 0)) continue;
        const int n = bound.Bits(box, nearest);
        if (n > 32) continue;
        ++planned;
        node_bits += n;
        uniform_bits += std::min(BoundBits(transform.m, v.vp, v.tolerance, nearest), 32);
        const double limit = bound.ErrorPx(box, n, nearest);
        ASSERT_LE(limit, v.tolerance);
        ChipWindow(points, cube, transform.m, v.vp, n, &x, &y, &clipped);
        for (size_t k = 0; k < cell.size(); ++k) {
          if (clipped[k]) continue;
          const size_t i = cell[k];
          long double c[4];
          const long double p[3] = {set.xyz[3 * i], set.xyz[3 * i + 1], set.xyz[3 * i + 2]};
          const Mat pmv = v.projection * v.modelview;
          for (int row = 0; row < 4; ++row) {
            c[row] = (long double)pmv.m[row] * p[0] + (long double)pmv.m[4 + row] * p[1] +
                     (long double)pmv.m[8 + row] * p[2] + pmv.m[12 + row];
          }
          const long double wx = v.vp.x + 0.5L * v.vp.width * (1 + c[0] / c[3]);
          const long double wy = v.vp.y + 0.5L * v.vp.height * (1 + c[1] / c[3]);
          const double error = double(std::hypot((long double)x[k] - wx, (long double)y[k] - wy));
          ++kept;
          if (!(c[3] > 0) || !(error <= limit)) {
            ++violations;
            ADD_FAILURE() << set.name << " view " << view << " (" << kKinds[v.kind]
                          << ") cell of " << cell.size() << ": error " << error
                          << " px > NodeBound " << limit << " at " << n << " bits";
          }
          worst_over_bound = std::max(worst_over_bound, error / limit);
        }
      }
    }
    EXPECT_EQ(violations, 0) << set.name;
    EXPECT_GT(kept, 1000) << set.name;
    std::printf("[ node     ] %-12s cells planned %d, kept %ld, violations %ld, worst error / "
                "bound %.3f, mean bits %.2f (BoundBits at the same depth %.2f)\n",
                set.name.c_str(), planned, kept, violations, worst_over_bound,
                node_bits / std::max(planned, 1), uniform_bits / std::max(planned, 1));
  }
}

// The depth guard of NodeBound::Bits: a node that the near plane cuts must
// have its depth error within the tolerance in NDC (2 tol / max(W, H)), so
// the chip's near-plane clip decisions differ from the exact ones only
// within the tolerance of the plane; the same node well inside the depth
// range needs only the x, y bound.
TEST(NodeBound, DepthGuardAtTheNearPlane) {
  const Viewport vp{0, 0, 1024, 768, 0.0, 1.0};
  const double near = 1.6, far = 100, tol = 1.0;
  // The cube at eye z = -2 + 0.5 u_z.
  // A wide (about 125 degree) view: the x, y rows are small next to z and w,
  // so x and y need fewer bits than the near-plane decision does.
  const Mat transform = Frustum(-3, 3, -2.25, 2.25, near, far) * Translate(0, 0, -2) *
                        Scale(0.5, 0.5, 0.5);
  const NodeBound bound(transform.m, vp, tol);
  NormalizedBox cut, inside;
  for (int a = 0; a < 2; ++a) {
    cut.lo[a] = inside.lo[a] = -0.2;
    cut.hi[a] = inside.hi[a] = 0.2;
  }
  cut.lo[2] = 0.6;  // eye z -1.7 .. -1.55: across the near plane at -1.6
  cut.hi[2] = 0.9;
  inside.lo[2] = -0.9;  // eye z -2.45 .. -2.3
  inside.hi[2] = -0.6;
  auto xy_bits = [&](const NormalizedBox& box, double nearest) {
    int n = 2;
    while (n <= 32 && !(bound.ErrorPx(box, n, nearest) <= tol)) ++n;
    return n;
  };
  const double eps = 2 * tol / 1024;
  // Cut by the near plane: charged at the near plane, and guarded.
  const int cut_bits = bound.Bits(cut, near);
  ASSERT_LE(cut_bits, 32);
  // Here the guard costs bits: x, y alone would leave the near-plane
  // decision up to several times the tolerance off.
  EXPECT_GT(cut_bits, xy_bits(cut, near));
  EXPECT_GT(bound.DepthErrorNdc(cut, xy_bits(cut, near), near), eps);
  EXPECT_LE(bound.DepthErrorNdc(cut, cut_bits, near), eps);
  if (cut_bits > 2) {
    // Minimal: one bit less fails the x, y bound or the depth guard.
    EXPECT_TRUE(bound.ErrorPx(cut, cut_bits - 1, near) > tol ||
                bound.DepthErrorNdc(cut, cut_bits - 1, near) > eps);
  }
  // Well inside: no guard, exactly the x, y bits.
  const double w_inside = 2.3;
  EXPECT_EQ(bound.Bits(inside, w_inside), xy_bits(inside, w_inside));
  std::printf("[ depth    ] near-plane node %d bits (x, y alone %d), inside node %d bits\n",
              cut_bits, xy_bits(cut, near), bound.Bits(inside, w_inside));
}

// Why the guard bits: §3.5 assumes the object fills the screen and its x, y
// rows are no larger than w's. Here a slab extends 90 times beyond a narrow
// (10 degree) view, flattened in depth by the modelview, just beyond the near
// plane: the x, y rows of clip_from_normalized are ~2^4 times the w row, so
// §3.5's count falls short, and quantised at it the chip misses the
// tolerance; at PlanUniform's bits (the chip's bound) it keeps it.
TEST(PrecisionGuarantee, SectionThreeFiveAloneCanViolateTheTolerance) {
  PointSet slab{"facing_slab", {}};
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double cx : {-8.0, 8.0}) {
    for (double cy : {-8.0, 8.0}) {
      slab.xyz.insert(slab.xyz.end(), {float(cx), float(cy), 0.0f});
    }
  }
  for (int i = 0; i < 4000; ++i) {  // dense where the view is
    slab.xyz.insert(slab.xyz.end(),
                    {float(0.09 * u(rng)), float(0.09 * u(rng)), float(1e-3 * u(rng))});
  }
  BoundingCube cube;
  ASSERT_TRUE(ComputeBoundingCube(slab.xyz.data(), 3, slab.xyz.size() / 3, &cube).ok());
  View v;
  v.vp = {0, 0, 1024, 1024, 0.0, 1.0};
  v.tolerance = 0.5;
  const double near = 0.95, top = near * std::tan(5.0 * kPi / 180);
  v.projection = Frustum(-top, top, -top, top, near, 100.0);
  v.modelview = Translate(0, 0, -1.0) * Scale(1, 1, 1.0 / 256);
  double on[16];
  cube.ObjectFromNormalized(on);
  Mat normalize;
  std::copy(on, on + 16, normalize.m);
  const Mat transform = (v.projection * v.modelview) * normalize;
  const UniformPlan plan = PlanUniform(v.projection.m, transform.m, v.vp, v.tolerance);
  ASSERT_TRUE(plan.reachable);
  EXPECT_GE(plan.guard_bits, 2);
  EXPECT_EQ(plan.bits, plan.bound_bits);
  auto worst_error = [&](int bits, size_t* kept) {
    std::vector<double> x, y;
    std::vector<uint8_t> clipped;
    ChipWindow(slab, cube, transform.m, v.vp, bits, &x, &y, &clipped);
    double worst = 0;
    *kept = 0;
    for (size_t i = 0; i < clipped.size(); ++i) {
      if (clipped[i]) continue;
      ++*kept;
      const long double p[4] = {slab.xyz[3 * i], slab.xyz[3 * i + 1],
                                slab.xyz[3 * i + 2], 1};
      const Mat pmv = v.projection * v.modelview;
      long double c[4] = {0, 0, 0, 0};
      for (int row = 0; row < 4; ++row) {
        for (int k = 0; k < 4; ++k) c[row] += (long double)pmv.m[k * 4 + row] * p[k];
      }
      const long double wx = 0.5L * v.vp.width * (1 + c[0] / c[3]);
      const long double wy = 0.5L * v.vp.height * (1 + c[1] / c[3]);
      worst = std::max(worst, double(std::hypot((long double)x[i] - wx,
                                                (long double)y[i] - wy)));
    }
    return worst;
  };
  size_t kept_paper = 0, kept_plan = 0;
  const double at_paper = worst_error(plan.paper_bits, &kept_paper);
  const double at_plan = worst_error(plan.bits, &kept_plan);
  std::printf("[ guarantee] facing slab, 10 deg view, 1024x1024, tolerance "
              "%.2f px: §3.5 %d bits -> worst %.3f px over %zu kept vertices; "
              "plan %d bits (guard %d) -> worst %.3f px (bound %.3f)\n",
              v.tolerance, plan.paper_bits, at_paper, kept_paper, plan.bits,
              plan.guard_bits, at_plan,
              BoundErrorPx(transform.m, v.vp, plan.bits, plan.nearest_distance));
  EXPECT_GT(kept_paper, 1000u);
  EXPECT_GT(at_paper, v.tolerance);
  EXPECT_LE(at_plan, v.tolerance);
}

}  // namespace
}  // namespace vpsim
