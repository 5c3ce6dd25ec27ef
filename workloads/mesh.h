// Mesh: an indexed triangle mesh as the workloads hand it to the driver. Plain
// arrays, not a half-edge structure: the driver packs vertex streams and index
// lists, and needs neither adjacency nor the topology rules (manifoldness) a
// half-edge mesh imposes.
#ifndef VPSIM_WORKLOADS_MESH_H_
#define VPSIM_WORKLOADS_MESH_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vpsim {

struct Mesh {
  // xyz interleaved, 3 floats per vertex, in the file's units. Single
  // precision because that is what the file readers (OpenMesh) produce; the
  // object is normalised to its bounding cube later (DESIGN.md §3).
  std::vector<float> positions;
  // xyz per vertex, same count as positions, unit length (to float rounding)
  // and finite. See mesh_loader.h for where they come from.
  std::vector<float> normals;
  // Triangles, 3 indices per face, each < vertex_count(). Polygons of the file
  // are fan-triangulated, so a file face of n corners gives n - 2 triangles.
  std::vector<uint32_t> indices;
  // The file the mesh came from, as passed to LoadMesh.
  std::string source;
  // How many vertices kept the normal stored in the file; the others have a
  // computed one. 0 for a file without normals.
  size_t file_normal_count = 0;
  // Vertices no triangle uses. Kept (dropping them would renumber the file's
  // vertices), but worth knowing: they still cost bus bytes if drawn as a
  // vertex array.
  size_t unreferenced_vertex_count = 0;
  // OpenMesh's diagnostics for a file that loaded anyway (for example a
  // missing OBJ material library), repeated lines folded; empty when quiet.
  std::string warnings;

  size_t vertex_count() const { return positions.size() / 3; }
  size_t triangle_count() const { return indices.size() / 3; }
};

// Axis-aligned bounding box of all vertices, used vertices or not (they are
// part of the stream). For a mesh without vertices min and max are all 0.
struct BoundingBox {
  double min[3] = {0.0, 0.0, 0.0};
  double max[3] = {0.0, 0.0, 0.0};
};

inline BoundingBox ComputeBoundingBox(const Mesh& mesh) {
  BoundingBox box;
  if (mesh.vertex_count() == 0) return box;
  for (size_t axis = 0; axis < 3; ++axis) {
    box.min[axis] = box.max[axis] = mesh.positions[axis];
  }
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    for (size_t axis = 0; axis < 3; ++axis) {
      const double x = mesh.positions[3 * v + axis];
      box.min[axis] = std::min(box.min[axis], x);
      box.max[axis] = std::max(box.max[axis], x);
    }
  }
  return box;
}

}  // namespace vpsim

#endif  // VPSIM_WORKLOADS_MESH_H_
