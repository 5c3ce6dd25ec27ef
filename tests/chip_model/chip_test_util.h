// Helpers shared by the chip model's tests: a frame statistic by name, the
// test views of the cube, the start of a frame's stream, and comparing two
// chips' output vertices.
#ifndef VPSIM_TESTS_CHIP_MODEL_CHIP_TEST_UTIL_H_
#define VPSIM_TESTS_CHIP_MODEL_CHIP_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "chip_model/chip.h"
#include "core/stats.h"
#include "driver/stream_encoder.h"

namespace vpsim::chip_test {

// The statistic group.name of a frame's statistics (a test failure and -1
// when there is none).
inline double Stat(const std::vector<StatValue>& stats,
                   const std::string& group, const std::string& name) {
  for (const StatValue& s : stats) {
    if (s.group == group && s.name == name) return s.value;
  }
  ADD_FAILURE() << "no statistic " << group << "." << name;
  return -1;
}

// A perspective view of the normalised cube at (offset_x, 0, -4), so that
// some vertices fall outside the volume (column-major).
inline void ViewMatrix(double offset_x, double m[16]) {
  const double f = 1.0 / std::tan(25.0 * std::numbers::pi / 180.0), n = 1,
               fa = 10;
  for (int i = 0; i < 16; ++i) m[i] = 0;
  m[0] = f;
  m[5] = f;
  m[10] = -(fa + n) / (fa - n);
  m[11] = -1;
  m[12] = f * offset_x;
  m[14] = -(fa + n) / (fa - n) * -4.0 - 2 * fa * n / (fa - n);
  m[15] = 4.0;
}

// A perspective view of the cube turned by `angle` about y, 4 units away: a
// slowly changing matrix over frames for the temporal tests (§5.2).
inline void TurnedView(double angle, double m[16]) {
  const double f = 1.0 / std::tan(30.0 * std::numbers::pi / 180.0), n = 0.5,
               fa = 50;
  const double c = std::cos(angle), s = std::sin(angle), distance = 4;
  const double r[3][3] = {{c, 0, s}, {0, 1, 0}, {-s, 0, c}};
  for (int i = 0; i < 16; ++i) m[i] = 0;
  for (int col = 0; col < 3; ++col) {
    m[4 * col + 0] = f * r[0][col];
    m[4 * col + 1] = f * r[1][col];
    m[4 * col + 2] = -(fa + n) / (fa - n) * r[2][col];
    m[4 * col + 3] = -r[2][col];
  }
  m[14] = (fa + n) / (fa - n) * distance - 2 * fa * n / (fa - n);
  m[15] = distance;
}

// Clears e and starts a frame: stream begin, transform m, a 1024 x 1024
// viewport.
inline void BeginFrame(StreamEncoder& e, const double m[16]) {
  e.Clear();
  e.Begin();
  e.SetTransform(m);
  e.SetViewport(0, 0, 1024, 1024, 0, 1);
}

// The two chips' last frames have the same output vertices, clip flags and
// window coordinates exactly.
inline void ExpectSameOutput(const Chip& a, const Chip& b, int frame) {
  const FrameOutput& x = a.last_frame_output();
  const FrameOutput& y = b.last_frame_output();
  ASSERT_EQ(x.vertex_count(), y.vertex_count());
  for (size_t i = 0; i < x.vertex_count(); ++i) {
    ASSERT_EQ(x.clipped[i], y.clipped[i])
        << "frame " << frame << " vertex " << i;
    ASSERT_EQ(x.x[i], y.x[i]) << "frame " << frame << " vertex " << i;
    ASSERT_EQ(x.y[i], y.y[i]) << "frame " << frame << " vertex " << i;
    ASSERT_EQ(x.z[i], y.z[i]) << "frame " << frame << " vertex " << i;
    ASSERT_EQ(x.w[i], y.w[i]) << "frame " << frame << " vertex " << i;
  }
}

}  // namespace vpsim::chip_test

#endif  // VPSIM_TESTS_CHIP_MODEL_CHIP_TEST_UTIL_H_
