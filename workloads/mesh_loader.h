// LoadMesh: reads a triangle mesh from a file through OpenMesh's readers.
//
// Formats, chosen by the file name's extension (case-insensitive):
//   .ply  ASCII, binary little- or big-endian
//   .obj  Wavefront OBJ: "v", "vn" and "f" (materials, texture coordinates,
//         lines and points are ignored; OpenMesh still opens an "mtllib",
//         relative to the working directory, and a missing one becomes a
//         warning)
//   .off  ASCII or "OFF BINARY", optionally NOFF with normals
//   .stl  ASCII or binary (binary when the size is exactly 84 + 50 n bytes
//         for the n triangles the header declares, as OpenMesh decides)
// and each of them with a further .xz suffix, decompressed in memory. At
// most kMaxMeshFileBytes, before and after decompression.
//
// What the mesh holds:
// - Vertices in file order, none dropped or merged, except STL: it stores
//   corners, not vertices, and OpenMesh merges corners at exactly equal
//   positions, so an STL mesh has fewer vertices than 3 x facets.
// - Polygons fan-triangulated from their first corner (fine for the convex
//   polygons mesh files hold; a concave polygon may get folded triangles).
// - Normals: a vertex's normal from the file, normalised, when the file has
//   one for it (for OBJ, the "vn" of the last face corner naming the vertex,
//   which is what OpenMesh keeps); otherwise, or when the file's normal has
//   zero length, the area-weighted sum of the normals of the triangles using
//   the vertex, normalised. A vertex without such a normal (used by no
//   triangle, or only by zero-area ones, or whose triangles cancel) gets +z,
//   (0, 0, 1): any unit vector is as good for a vertex that lights nothing.
//   STL facet normals are not used: they are per facet, not per vertex.
//
// Errors (the Status message starts with the path, then the reason, with the
// line or element number where known; vertex and face numbers are 0-based in
// file order): a missing or unreadable file; an empty file; a bad or
// truncated .xz stream; an unknown extension; a file the format's rules or
// OpenMesh reject; no faces; a non-finite coordinate or normal; a face with
// fewer than 3 corners, a corner index outside the vertex list, or the same
// vertex twice; fewer vertices or faces in the data than the header declares.
// Where OpenMesh would silently skip or alter data (an OBJ "v" line it cannot
// parse, a face with a repeated or invalid index, a degenerate STL facet, a
// short file), the file is checked before OpenMesh reads it, and the counts
// OpenMesh delivers are compared with the file's, so the load fails instead.
// On an error *mesh is left unchanged.
//
// OpenMesh's messages (omerr, omlog, omout) are captured while it reads:
// they go into the error message, or into Mesh::warnings on success, not to
// the terminal. OpenMesh's readers are not thread-safe (they keep per-read
// state in global singletons), so LoadMesh serialises its calls into them;
// OpenMesh used elsewhere in the process during a load is not serialised, and
// its messages from that time land in the load's capture.
#ifndef VPSIM_WORKLOADS_MESH_LOADER_H_
#define VPSIM_WORKLOADS_MESH_LOADER_H_

#include <cstddef>
#include <string>

#include "core/status.h"
#include "workloads/mesh.h"

namespace vpsim {

// A bound on the bytes of a mesh file after decompression: well above the
// largest model the paper uses (a few MB), low enough that a corrupt or
// hostile .xz cannot exhaust memory.
inline constexpr size_t kMaxMeshFileBytes = size_t{1} << 30;

Status LoadMesh(const std::string& path, Mesh* mesh);

}  // namespace vpsim

#endif  // VPSIM_WORKLOADS_MESH_LOADER_H_
