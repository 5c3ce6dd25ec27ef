// Scene files: what `vpsim run SCENE` draws. YAML read with yaml-cpp (JSON
// is valid YAML, so a .json scene works too). A scene names meshes (files or
// procedural generators), objects that draw them with transforms and
// instances, a camera path (an orbit, or a key-framed fly-through), the
// viewport, the precision policy, the chip configuration, lights and
// materials. scenes/README.md documents every key with an example; the
// schema in brief (every key optional unless marked):
//
//   name: text
//   chip: geforce2 | path/to/chip.cfg     (a path is relative to the scene)
//   viewport: {width: 1024, height: 1024}            (1..VP_MAX_VIEWPORT_DIM)
//   precision: {mode: uniform | view-dependent | float32,
//               tolerance_px: 1, bits: 0}            (bits 0 = planned, 2..32)
//   camera:
//     fov_degrees: 60           (0, 180)
//     far_over_near: 100        > 1, when far is not given
//     near: N, far: F           world units; orbit: both optional (derived
//                               from the scene's bounds as `vpsim run` does)
//     path:                     required
//       type: orbit             frames (required), center [x,y,z], radius,
//                               distance_scale, elevation_degrees
//       type: fly-through       frames, interpolation: linear | catmull-rom,
//                               keys: [{frame, eye, target, up}, ...]
//   meshes:                     name -> {file: PATH (relative to the scene),
//                               optional: false} or {procedural: {type: terrain
//                               | assembly | molecule, ...generator
//                               parameters}}
//   materials:                  name -> {ambient, diffuse, specular,
//                               emission: [r,g,b,a], shininess: 0..128}
//   lights:                     up to 8: {type: directional | point | spot,
//                               position or direction, ambient, diffuse,
//                               specular, attenuation: {constant, linear,
//                               quadratic}, spot_direction, spot_exponent
//                               0..128, spot_cutoff_degrees 0..90}
//   objects:                    required, >= 1: {mesh: NAME, material: NAME,
//                               fit: RADIUS, transform: T, instances: [T, ...]}
//
// A transform T is a map applied in the order scale, rotate, translate:
// {translate: [x,y,z], rotate: {axis: [x,y,z], degrees: A}, scale: s or
// [sx,sy,sz]}, or {matrix: [16 numbers, column-major]}. An object with
// instances draws its mesh once per instance with transform * instance.
//
// Errors: every one names the file, the line (1-based) and the key path
// ("scene.yaml:14: camera.path.frames: expected an integer in [1, 1000000],
// got 'many'"): YAML syntax errors, unknown keys, wrong types, impossible
// values (non-finite numbers, zero-length axes, out-of-range counts, a
// fly-through whose view direction becomes parallel to its up vector), and
// references to meshes or materials that are not declared. Sizes are
// checked before anything is allocated: a procedural mesh above
// kMaxProceduralTriangles, more than kMaxSceneInstances draws per frame, or
// more than kMaxSceneTriangles drawn per frame is rejected by ParseScene,
// which reads no other file.
//
// Lights and materials are parsed and validated into the structs below;
// tools/scene_run.h applies them (a scene with lights is lit).
#ifndef VPSIM_WORKLOADS_SCENE_H_
#define VPSIM_WORKLOADS_SCENE_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "workloads/camera_path.h"
#include "workloads/procedural.h"

namespace vpsim {

inline constexpr size_t kMaxSceneFileBytes = size_t{16} << 20;
// Draws per frame (one per instance): each is a vpDrawElements with its own
// modelview.
inline constexpr uint64_t kMaxSceneInstances = uint64_t{1} << 20;
// Triangles drawn per frame, all instances: what the chip model transforms
// and the reference checks each frame.
inline constexpr uint64_t kMaxSceneTriangles = uint64_t{1} << 27;
inline constexpr int kMaxSceneFrames = 1000000;
inline constexpr int kMaxSceneLights = 8;  // OpenGL's GL_MAX_LIGHTS minimum

using Matrix4 = std::array<double, 16>;  // column-major

struct SceneMesh {
  std::string name;
  int line = 0;
  enum class Kind { kFile, kTerrain, kAssembly, kMolecule } kind = Kind::kFile;
  std::string file;  // kFile: the path, resolved against the scene's folder
  // kFile: a missing file skips the mesh and the objects drawing it (with a
  // note in SceneGeometry::skipped) instead of failing; other load errors
  // still fail.
  bool optional = false;
  TerrainParams terrain;
  AssemblyParams assembly;
  MoleculeParams molecule;
};

struct SceneMaterial {
  std::string name;
  std::array<double, 4> ambient = {0.2, 0.2, 0.2, 1.0};  // OpenGL defaults
  std::array<double, 4> diffuse = {0.8, 0.8, 0.8, 1.0};
  std::array<double, 4> specular = {0.0, 0.0, 0.0, 1.0};
  std::array<double, 4> emission = {0.0, 0.0, 0.0, 1.0};
  double shininess = 0.0;  // [0, 128] (§6: specular power up to 128)
};

struct SceneLight {
  enum class Type { kDirectional, kPoint, kSpot } type = Type::kDirectional;
  // World coordinates (set with the view matrix loaded, as OpenGL
  // transforms a light's position by the modelview of the vpLight call);
  // w = 0 for a directional light (the direction it shines from), 1
  // otherwise.
  std::array<double, 4> position = {0.0, 0.0, 1.0, 0.0};
  std::array<double, 4> ambient = {0.0, 0.0, 0.0, 1.0};
  std::array<double, 4> diffuse = {1.0, 1.0, 1.0, 1.0};
  std::array<double, 4> specular = {1.0, 1.0, 1.0, 1.0};
  double constant_attenuation = 1.0, linear_attenuation = 0.0,
         quadratic_attenuation = 0.0;  // >= 0, not all 0
  std::array<double, 3> spot_direction = {0.0, 0.0, -1.0};
  double spot_exponent = 0.0;          // [0, 128]
  double spot_cutoff_degrees = 180.0;  // [0, 90] for a spot, else 180
};

struct SceneObject {
  int line = 0;
  size_t mesh = 0;    // index into Scene::meshes
  int material = -1;  // index into Scene::materials, -1: none
  // > 0: before the models, centre the mesh's bounding box on the origin and
  // scale it uniformly so its bounding sphere has this radius (meshes come
  // in any units: a scanned bunny in metres, a protein in Ångström).
  double fit_radius = 0.0;
  // Model matrices, one draw each: transform * instance (or the transform
  // alone without instances). For a procedural mesh with its own instances
  // (assembly, molecule) each of these is applied to every generated
  // instance.
  std::vector<Matrix4> models;
};

struct SceneCamera {
  double fov_degrees = 60.0;
  double far_over_near = 100.0;
  double near = 0.0, far = 0.0;  // 0: derived
  enum class PathType { kOrbit, kFlyThrough } path = PathType::kOrbit;
  int frames = 0;
  // Orbit.
  bool has_center = false;
  std::array<double, 3> center = {0, 0, 0};
  double radius = 0.0;  // 0: distance_scale x "the scene fills the view"
  double distance_scale = 1.0;
  double elevation_degrees = 20.0;  // as `vpsim run` (0.35 rad)
  // Fly-through.
  CameraInterpolation interpolation = CameraInterpolation::kCatmullRom;
  std::vector<CameraKey> keys;  // frames integer valued, increasing, first 0
};

struct Scene {
  std::string path;  // as given, for messages
  std::string name;
  std::string chip = "geforce2";  // a shipped name or a resolved .cfg path
  int width = 1024, height = 1024;
  std::string mode = "uniform";  // uniform | view-dependent | float32
  double tolerance_px = 1.0;
  int bits = 0;
  SceneCamera camera;
  std::vector<SceneMesh> meshes;
  std::vector<SceneMaterial> materials;
  std::vector<SceneLight> lights;
  std::vector<SceneObject> objects;
};

// Parses and validates a scene's text; `path` names it in messages and
// resolves relative file names (against its folder). Reads no files.
Status ParseScene(const std::string& text, const std::string& path,
                  Scene* scene);
// Reads the file (at most kMaxSceneFileBytes) and parses it.
Status ReadScene(const std::string& path, Scene* scene);

// The geometry of a parsed scene: its meshes loaded (LoadMesh) or generated,
// and one draw per instance.
struct SceneDraw {
  uint32_t mesh = 0;  // index into SceneGeometry::meshes
  int material = -1;
  Matrix4 model{};
};
struct SceneGeometry {
  std::vector<Mesh> meshes;
  std::vector<SceneDraw> draws;
  uint64_t drawn_triangles = 0, drawn_vertices = 0;  // per frame
  // One line per optional mesh whose file is absent ("meshes.dragon:
  // ../x.ply: absent, skipped with its 1 object").
  std::vector<std::string> skipped;
  // Axis-aligned bounds of every draw's transformed mesh bounding box.
  double min[3] = {0, 0, 0}, max[3] = {0, 0, 0};
};
// Errors name the scene file, the line of the mesh and the loader's reason.
Status BuildSceneGeometry(const Scene& scene, SceneGeometry* geometry);

// The camera of frame f (0 <= f < camera.frames) and the near and far plane
// distances, given the geometry's bounds for an orbit without a centre or
// radius and for planes the scene does not set: the orbit's radius is
// distance_scale x (bounding radius / sin(fov / 2)), so 1 makes the scene's
// bounding sphere fill the view; near is half the distance to the sphere
// (at least 1e-3 x the distance) and far = near x far_over_near, as
// `vpsim run` places its camera around a mesh.
CameraPose ScenePose(const Scene& scene, const SceneGeometry& geometry,
                     int frame);
void SceneClipPlanes(const Scene& scene, const SceneGeometry& geometry,
                     double* near, double* far);

}  // namespace vpsim

#endif  // VPSIM_WORKLOADS_SCENE_H_
