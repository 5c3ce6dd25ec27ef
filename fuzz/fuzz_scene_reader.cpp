// libFuzzer: the scene reader on arbitrary text, then the geometry and every
// camera pose of whatever it accepts when that is small (procedural meshes
// only, at most 2^18 triangles: the fuzzer's memory limit is not the
// reader's). Any input may be rejected; none may crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "workloads/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vpsim::Scene scene;
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (!vpsim::ParseScene(text, "fuzz.yaml", &scene).ok()) return 0;
  uint64_t triangles = 0;
  for (const vpsim::SceneObject& object : scene.objects) {
    const vpsim::SceneMesh& mesh = scene.meshes[object.mesh];
    uint64_t per = 0;
    switch (mesh.kind) {
      case vpsim::SceneMesh::Kind::kFile:
        return 0;  // would read a file named by the input
      case vpsim::SceneMesh::Kind::kTerrain:
        per = vpsim::TerrainTriangles(mesh.terrain);
        break;
      case vpsim::SceneMesh::Kind::kAssembly:
        per = vpsim::AssemblyTriangles(mesh.assembly);
        break;
      case vpsim::SceneMesh::Kind::kMolecule:
        per = vpsim::MoleculeTriangles(mesh.molecule);
        break;
    }
    triangles += per * object.models.size();
  }
  if (triangles > (uint64_t{1} << 18) || scene.camera.frames > 1000) return 0;
  vpsim::SceneGeometry geometry;
  if (!vpsim::BuildSceneGeometry(scene, &geometry).ok()) return 0;
  double near = 0, far = 0;
  vpsim::SceneClipPlanes(scene, geometry, &near, &far);
  for (int f = 0; f < scene.camera.frames; ++f) {
    (void)vpsim::ScenePose(scene, geometry, f);
  }
  return 0;
}
