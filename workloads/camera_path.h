// Camera paths for benchmark scenes: an orbit around a mesh, as the paper's
// measurements rotate each model in front of a fixed camera (§8).
#ifndef VPSIM_WORKLOADS_CAMERA_PATH_H_
#define VPSIM_WORKLOADS_CAMERA_PATH_H_

#include <span>

#include "workloads/mesh.h"

namespace vpsim {

// A look-at camera (gluLookAt's arguments), in the mesh's units.
struct CameraPose {
  double eye[3];
  double target[3];
  double up[3];
};

// The eye circles `center` once every `frame_count` frames, at distance
// `radius` and `elevation_radians` above the xz plane through the centre,
// looking at the centre with up = +y. Frame 0 sits on +z (the OpenGL default
// view direction, -z, then looks at the centre); the orbit runs
// counter-clockwise seen from +y, and frame numbers wrap: frame f and
// f + frame_count give the same pose. Requires frame_count > 0, radius > 0
// and |elevation_radians| < pi/2 (at the poles the view direction is
// parallel to up and the look-at basis is undefined); anything else is a
// caller's bug and fails a CHECK.
CameraPose OrbitPose(const double center[3], double radius,
                     double elevation_radians, int frame, int frame_count);

// A key of a fly-through: the pose at a frame.
struct CameraKey {
  double frame = 0;
  CameraPose pose{};
};
enum class CameraInterpolation {
  kLinear,      // piecewise linear between keys
  kCatmullRom,  // C1 Hermite through the keys, tangents by finite
                // differences over the key frames (non-uniform spacing)
};

// The pose at `frame` along a key-framed path: eye, target and up each
// interpolated, up re-orthogonalised later by the look-at. Before the first
// key and after the last, the end keys hold. Requires at least one key and
// strictly increasing key frames (the segment used is CHECKed); whether the result is a valid
// look-at (eye != target, view not parallel to up) is the caller's to check
// (ValidLookAt), as the scene reader does for every frame.
CameraPose FlyThroughPose(std::span<const CameraKey> keys,
                          CameraInterpolation interpolation, double frame);

// eye != target and the view direction not parallel to up (sine of the
// angle above 1e-6), all finite: gluLookAt's basis is defined.
bool ValidLookAt(const CameraPose& pose);

// gluLookAt's view matrix of a valid pose, column-major.
void LookAt(const CameraPose& pose, double m[16]);

// Writes the centre of the mesh's bounding box to `center` and returns the
// radius of the box's bounding sphere (half its diagonal), so an orbit at a
// larger radius keeps the whole mesh in front of the eye. 0 and the origin
// for a mesh without vertices.
double BoundingRadius(const Mesh& mesh, double center[3]);

}  // namespace vpsim

#endif  // VPSIM_WORKLOADS_CAMERA_PATH_H_
