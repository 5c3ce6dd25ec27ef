#include "workloads/camera_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "workloads/mesh.h"

namespace vpsim {
namespace {

// Each coordinate is a handful of double operations on values of order 1.
constexpr double kTolerance = 1e-12;

double Distance(const double a[3], const double b[3]) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

TEST(CameraPathTest, OrbitStartsOnPlusZAndTurnsTowardsPlusX) {
  const double center[3] = {1.0, 2.0, 3.0};
  const CameraPose start = OrbitPose(center, 2.0, 0.0, 0, 4);
  EXPECT_NEAR(start.eye[0], 1.0, kTolerance);
  EXPECT_NEAR(start.eye[1], 2.0, kTolerance);
  EXPECT_NEAR(start.eye[2], 5.0, kTolerance);
  const CameraPose quarter = OrbitPose(center, 2.0, 0.0, 1, 4);
  EXPECT_NEAR(quarter.eye[0], 3.0, kTolerance);
  EXPECT_NEAR(quarter.eye[1], 2.0, kTolerance);
  EXPECT_NEAR(quarter.eye[2], 3.0, kTolerance);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_EQ(start.target[axis], center[axis]);
  }
  EXPECT_EQ(start.up[0], 0.0);
  EXPECT_EQ(start.up[1], 1.0);
  EXPECT_EQ(start.up[2], 0.0);
}

TEST(CameraPathTest, ElevationRaisesTheEyeAtConstantDistance) {
  const double center[3] = {0.0, 0.0, 0.0};
  const double elevation = std::numbers::pi / 6;
  for (int frame = 0; frame < 36; ++frame) {
    const CameraPose pose = OrbitPose(center, 3.0, elevation, frame, 36);
    EXPECT_NEAR(Distance(pose.eye, center), 3.0, kTolerance) << frame;
    EXPECT_NEAR(pose.eye[1], 3.0 * std::sin(elevation), kTolerance) << frame;
  }
}

TEST(CameraPathTest, FramesWrapAroundTheOrbit) {
  const double center[3] = {0.5, -1.0, 0.25};
  for (const int frame : {-1, 7, 100}) {
    const int same = ((frame % 10) + 10) % 10;
    const CameraPose a = OrbitPose(center, 1.5, 0.3, frame, 10);
    const CameraPose b = OrbitPose(center, 1.5, 0.3, same, 10);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_EQ(a.eye[axis], b.eye[axis]) << frame;
    }
  }
}

TEST(CameraPathDeathTest, RejectsImpossibleOrbits) {
  const double center[3] = {0.0, 0.0, 0.0};
  EXPECT_DEATH(OrbitPose(center, 1.0, 0.0, 0, 0), "frame_count > 0");
  EXPECT_DEATH(OrbitPose(center, 0.0, 0.0, 0, 10), "radius > 0");
  EXPECT_DEATH(OrbitPose(center, 1.0, std::numbers::pi / 2, 0, 10),
               "elevation");
}

TEST(CameraPathTest, BoundingRadiusIsHalfTheBoxDiagonal) {
  Mesh mesh;
  mesh.positions = {-1, 0, 2, 3, 2, 2, 1, 1, 6};
  double center[3] = {0, 0, 0};
  const double radius = BoundingRadius(mesh, center);
  EXPECT_EQ(center[0], 1.0);
  EXPECT_EQ(center[1], 1.0);
  EXPECT_EQ(center[2], 4.0);
  EXPECT_NEAR(radius, std::sqrt(4.0 + 1.0 + 4.0), kTolerance);
}

TEST(CameraPathTest, BoundingRadiusOfAnEmptyMeshIsZero) {
  Mesh mesh;
  double center[3] = {9, 9, 9};
  EXPECT_EQ(BoundingRadius(mesh, center), 0.0);
  EXPECT_EQ(center[0], 0.0);
  EXPECT_EQ(center[1], 0.0);
  EXPECT_EQ(center[2], 0.0);
}

}  // namespace
}  // namespace vpsim
