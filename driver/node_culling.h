// View-frustum and back-face culling of octree nodes ("skip what a scene
// doesn't need", DESIGN.md; issue 3): vertices that no drawn triangle uses are
// neither sent nor transformed, and the skip is counted.
//
// GL clips and culls triangles, not vertices, so the unit of culling is the
// triangle: each triangle of the draw belongs to the octree leaf of its first
// vertex in octree order, and every node keeps, over the triangles of its
// subtree, the box of their vertices and the cone of their normals (§4.1's
// octree, built once per static buffer and index range). Per frame a walk
// from the root drops a whole subtree when
//  - frustum: its triangle box lies beyond one clip plane (-w <= x, y, z <= w)
//    by more than the chip's own error bound on clip coordinates at the
//    fewest bits of the frame's plan (transform_unit.h, 3 LSB per row): then
//    every vertex of every triangle of the subtree is outside that plane on
//    the chip's own output too, and GL draws nothing of them;
//  - back-face: every normal of the cone, at every point of the box, faces
//    away from the eye under GL's rule (vpFrontFace, vpCullFace). The facing
//    of a triangle is the sign of det[x y w] of its clip coordinates
//    (= twice its window area times w0 w1 w2, so for its visible, w > 0 part
//    exactly GL's), which equals n . (E_xyz - E_w p) with n = (p1 - p0) x
//    (p2 - p0), p a point of the triangle and E the eye in normalised
//    homogeneous coordinates (the null vector of the x, y, w rows of the
//    matrix). Evaluated exactly in double on the source geometry, so a
//    triangle is dropped only if its exact image is culled by GL; a triangle
//    a few ulps from edge-on is kept by the margin below.
// A vertex is skipped only when every triangle that uses it was dropped;
// surviving vertices keep their octree node's bits (the planner's answer
// does not depend on culling), so the chip's output for them is bit for bit
// what it is without culling. Degenerate triangles (n = 0, no area under any
// view) are left out of the cones for kBack (GL culls them as back faces,
// a = 0 is not > 0) but make a node uncullable for kFront.
//
// Margins: all node tests run in double; their terms carry relative rounding
// below 1e-14 (a handful of operations on values of one magnitude), and the
// tests demand a separation of kCullRelativeMargin = 1e-9 of that magnitude.
//
// Cost: the triangle lists, boxes and cones are built once (O(T log T));
// per frame the walk visits nodes only, verdicts are kept per leaf, and the
// per-vertex pass runs only for draws whose culled form can be cheaper
// (NodeCuller::Cull); the kept indices are O(kept triangles).
//
// Where the model stops: back-face culling is exact with respect to the
// double-precision geometry, not to the chip's rounded window positions. A
// triangle whose facing the screen tolerance does not decide (its exact
// doubled window area below 2 tol (|e1| + |e2|) + 4 tol^2 for edges e1, e2:
// sub-pixel or nearly edge-on) may show the other facing on the chip and be
// dropped all the same; GL on the exact positions would not draw it. The e2e
// tests check the facing on the chip's own output for every other triangle.
#ifndef VPSIM_DRIVER_NODE_CULLING_H_
#define VPSIM_DRIVER_NODE_CULLING_H_

#include <cstddef>
#include <cstdint>
#include <map>
#include <tuple>
#include <vector>

#include "chip_model/clip_divide_unit.h"
#include "driver/bounding_cube.h"
#include "driver/octree.h"
#include "driver/view_planner.h"

namespace vpsim {

inline constexpr double kCullRelativeMargin = 1e-9;

enum class CullFaceMode { kBack, kFront, kFrontAndBack };

struct NodeCullingPolicy {
  bool frustum = false;
  bool back_face = false;  // the client enabled face culling (VP_CULL_FACE)
  CullFaceMode face = CullFaceMode::kBack;
  bool front_is_ccw = true;  // vpFrontFace(VP_CCW), GL's default
  // Skip even when the culled form costs more bus bytes than the whole draw
  // (for measuring what culling saves in transform work).
  bool even_if_costlier = false;
  bool any() const { return frustum || back_face; }
};

// The triangles of one draw over one octree, grouped by node. Built once per
// (octree, index data) and kept by the driver.
struct CullingMesh {
  struct Node {
    uint32_t triangle_first = 0;  // [first, end) of `triangles`, whole subtree
    uint32_t triangle_end = 0;
    uint32_t subtree_end = 0;    // nodes [this, subtree_end) are the subtree
    double lo[3] = {0, 0, 0};    // box of the subtree triangles' vertices,
    double hi[3] = {0, 0, 0};    // normalised coordinates
    double axis[3] = {0, 0, 0};  // normal cone: unit axis and sin of the
    double sin_half_angle = 1;   // half angle (< 90 degrees when valid)
    bool cone_valid = false;     // false: no cone, never back-face culled
    bool has_degenerate = false;
  };
  std::vector<Node> nodes;  // parallel to Octree::nodes
  // Three octree positions (Octree::inverse of the source index) per
  // triangle, grouped by leaf in node order; and each one's place in the
  // draw's own triangle order.
  std::vector<uint32_t> triangles;
  std::vector<uint32_t> source_triangle;
  std::vector<uint32_t> slot_of_source;  // inverse of source_triangle
  // The same triangles in the draw's order, as octree positions.
  std::vector<uint32_t> by_source;
  // Leaves numbered in node order; each node's subtree holds the leaves
  // [leaf_first, leaf_end) (Node), each triangle belongs to one.
  uint32_t leaf_count = 0;
  std::vector<uint32_t> leaf_first, leaf_end;  // per node
  std::vector<uint32_t> leaf_of_source;        // per source triangle
  std::vector<uint32_t> leaf_node;             // per leaf, its node
  // Per leaf, of its own vertices (its node's range of the order): every
  // one is used by a triangle of this leaf (then a kept leaf sends them
  // all), and no triangle of another leaf uses any (then a dropped one
  // skips them all). The per-frame pass handles other leaves per vertex.
  std::vector<uint8_t> leaf_all_own, leaf_closed;
  // Per octree position p, the distinct leaves of its triangles, ascending:
  // vertex_leaves[vertex_leaves_first[p] .. vertex_leaves_first[p + 1]).
  std::vector<uint32_t> vertex_leaves_first, vertex_leaves;
  size_t triangle_count() const { return source_triangle.size(); }
};

// indices: the draw's source vertex ids, 3 per triangle (a trailing partial
// triangle is ignored, as GL does); null means non-indexed 0, 1, 2, ...
// over index_count vertices. Every index < tree.order.size() (CHECKed).
CullingMesh BuildCullingMesh(const Octree& tree, const float* positions,
                             size_t stride_floats, const BoundingCube& cube,
                             const uint32_t* indices, size_t index_count);

// What one frame's walk decided. The vectors keep their storage.
struct CullResult {
  // Per leaf: 0 kept, else the reason its subtree was dropped (the walk
  // decides per node, so a leaf's triangles share one verdict).
  std::vector<uint8_t> verdict;
  // kept_before[l]: kept leaves before leaf l (leaf_count + 1 entries).
  std::vector<uint32_t> kept_before;
  uint64_t nodes_frustum = 0, nodes_back_face = 0;  // nodes in dropped subtrees
  uint64_t triangles_frustum = 0, triangles_back_face = 0;
  uint64_t triangles_kept = 0;
  uint64_t nodes_visited = 0;
  bool all_kept = true;

  bool KeepsTriangle(const CullingMesh& mesh, size_t source_triangle) const {
    return verdict[mesh.leaf_of_source[source_triangle]] == 0;
  }
  // Whether the vertex at an octree position is sent: some triangle that
  // uses it is kept. The range of its leaves answers most vertices (none
  // kept in it, or the first or last kept); the others look at each leaf.
  bool KeepsVertex(const CullingMesh& mesh, uint32_t position) const {
    const uint32_t first = mesh.vertex_leaves_first[position];
    const uint32_t end = mesh.vertex_leaves_first[position + 1];
    if (first == end) return false;  // used by no triangle
    if (all_kept) return true;
    const uint32_t lo = mesh.vertex_leaves[first],
                   hi = mesh.vertex_leaves[end - 1];
    if (kept_before[hi + 1] == kept_before[lo]) return false;
    if (verdict[lo] == 0 || verdict[hi] == 0) return true;
    for (uint32_t i = first + 1; i + 1 < end; ++i) {
      if (verdict[mesh.vertex_leaves[i]] == 0) return true;
    }
    return false;
  }
  // The reason for a skipped vertex: its first leaf's.
  uint8_t VertexReason(const CullingMesh& mesh, uint32_t position) const {
    const uint32_t first = mesh.vertex_leaves_first[position];
    return first == mesh.vertex_leaves_first[position + 1]
               ? 0
               : verdict[mesh.vertex_leaves[first]];
  }
};
inline constexpr uint8_t kDroppedByFrustum = 1;
inline constexpr uint8_t kDroppedByBackFace = 2;

// The chip's clip-coordinate error bound per row (x, y, z, w) for vertices
// of `bits` bits: kTransformErrorLsb LSB scaled by the row's exponent.
void ClipErrorBound(const double clip_from_normalized[16], int bits,
                    double error[4]);

// The walk. clip_error: ClipErrorBound at the fewest bits any vertex of the
// draw is sent with (a larger error only keeps more).
void CullNodes(const CullingMesh& mesh, const Octree& tree,
               const double clip_from_normalized[16],
               const double clip_error[4], const NodeCullingPolicy& policy,
               CullResult* result);

// det[x y w] of three clip-space vertices (column-major 4x4 matrix applied
// to normalised points): > 0 is counter-clockwise in window coordinates when
// all w > 0. For tests and for the reference of the node test.
double ClipOrientation(const double clip_from_normalized[16],
                       const double p0[3], const double p1[3],
                       const double p2[3]);

// A culled draw as it is sent: the kept octree positions in octree order,
// the planner's ranges restricted to them (same bits), and the kept
// triangles in the draw's own order (GL draws in submission order) as
// indices into the sent vertices.
struct CulledDraw {
  std::vector<uint32_t> order;  // source vertex of each sent vertex
  std::vector<PlannedRange> ranges;
  std::vector<uint32_t> indices;
  // Skipped vertices by the reason the node of their first triangle was
  // dropped; unreferenced: used by no triangle at all.
  uint64_t vertices_frustum = 0, vertices_back_face = 0,
           vertices_unreferenced = 0;
  uint64_t triangles_kept = 0;
};

// The draw's triangle data, naming what the culling mesh is built from.
struct CullingSource {
  const float* positions = nullptr;  // the whole static buffer, xyz
  size_t stride_floats = 3;
  const BoundingCube* cube = nullptr;
  const uint32_t* indices = nullptr;  // source ids, or null: non-indexed
  size_t index_count = 0;
  // Resident index data: the mesh is kept per (buffer_id, first_index,
  // index_count) and rebuilt when version or the octree changes. 0: client
  // indices, built for this draw only; non-indexed draws are kept per octree.
  uint32_t buffer_id = 0;
  uint64_t version = 0;
  uint32_t first_index = 0;
  bool indexed = false;
};

// Keeps the culling meshes of the draws it has seen and the frame's scratch.
class NodeCuller {
 public:
  enum class Outcome {
    kNothingDropped,  // every triangle kept: send the draw as it is
    kDeclined,        // the culled form would cost whole_bytes or more
    kCulled,          // *out holds the culled form, indices included
  };
  // Walks the nodes; when triangles were dropped, prices the culled form
  // (kept vertices at their ranges' bits plus the kept triangles' indices,
  // stream_encoder.h's packet sizes) against whole_bytes, what the draw
  // costs sent whole, and fills *out only when it is cheaper. A lower bound
  // of the price (the vertices of kept leaves that are surely sent) is
  // checked first, so a draw that cannot win is declined without the
  // per-vertex pass.
  Outcome Cull(const Octree& tree, const CullingSource& source,
               const double clip_from_normalized[16],
               const std::vector<PlannedRange>& ranges,
               const NodeCullingPolicy& policy, uint64_t whole_bytes,
               CulledDraw* out);
  const CullResult& last_result() const { return result_; }
  // The triangles the last Cull walked (null if it returned before the
  // walk); valid until the next Cull.
  const CullingMesh* last_mesh() const { return last_mesh_; }

 private:
  struct Kept {
    uint64_t octree_id = 0;
    uint64_t version = 0;
    CullingMesh mesh;
  };
  std::map<std::tuple<uint32_t, uint32_t, size_t, uint64_t>, Kept> meshes_;
  CullingMesh scratch_mesh_;
  CullResult result_;
  const CullingMesh* last_mesh_ = nullptr;
  void EmitIndices(const CullingMesh& mesh, const Octree& tree,
                   CulledDraw* out);
  std::vector<uint32_t> sent_at_;  // octree position -> sent index
};

}  // namespace vpsim

#endif  // VPSIM_DRIVER_NODE_CULLING_H_
