#include "driver/node_culling.h"

#include <algorithm>
#include <cmath>

#include "chip_model/transform_unit.h"
#include "core/check.h"
#include "driver/stream_encoder.h"

namespace vpsim {
namespace {

double Det3(double a0, double a1, double a2, double b0, double b1, double b2,
            double c0, double c1, double c2) {
  return a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) +
         a2 * (b0 * c1 - b1 * c0);
}

// The generalised cross product of three 4-vectors: e_j = (-1)^j det of the
// 3x3 left when column j is removed. By Cauchy-Binet, det(R V) for a 3x4 R
// and 4x3 V is cross4(rows of R) . cross4(columns of V); for columns
// (p_i, 1), cross4 = (n, -n . p0) with n = (p1 - p0) x (p2 - p0).
void Cross4(const double a[4], const double b[4], const double c[4],
            double e[4]) {
  const int keep[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  for (int j = 0; j < 4; ++j) {
    const int* k = keep[j];
    const double d = Det3(a[k[0]], a[k[1]], a[k[2]], b[k[0]], b[k[1]], b[k[2]],
                          c[k[0]], c[k[1]], c[k[2]]);
    e[j] = (j % 2 == 0) ? d : -d;
  }
}

// The fewest bits (1..32) that hold indices 0..largest, as the driver sends
// them.
int IndexBits(uint32_t largest) {
  int bits = 1;
  while (bits < 32 && (uint64_t{1} << bits) <= largest) ++bits;
  return bits;
}

void Row(const double m[16], int r, double out[4]) {
  for (int j = 0; j < 4; ++j) out[j] = m[4 * j + r];
}

struct CullWalk {
  const CullingMesh& mesh;
  const double* m;
  const NodeCullingPolicy& policy;
  CullResult* result;
  double plane[6][4];      // inside: plane . (p, 1) >= 0
  double plane_margin[6];  // the chip's clip error on that plane function
  double eye[4];           // E: null vector of the x, y, w rows
  double face_sign;        // g = face_sign (E_xyz - E_w p); cull if n . g < 0

  void Drop(uint32_t index, uint8_t reason) {
    const CullingMesh::Node& node = mesh.nodes[index];
    const uint64_t nodes = node.subtree_end - index;
    const uint64_t triangles = node.triangle_end - node.triangle_first;
    if (reason == kDroppedByFrustum) {
      result->nodes_frustum += nodes;
      result->triangles_frustum += triangles;
    } else {
      result->nodes_back_face += nodes;
      result->triangles_back_face += triangles;
    }
    std::fill(result->verdict.begin() + mesh.leaf_first[index],
              result->verdict.begin() + mesh.leaf_end[index], reason);
    result->all_kept = false;
  }

  void Keep(const CullingMesh::Node& node) {
    result->triangles_kept += node.triangle_end - node.triangle_first;
  }

  // 1: every point of the box beyond plane k; 2: every point inside; 0: both.
  int Side(const CullingMesh::Node& node, int k) const {
    const double* c = plane[k];
    double lo = c[3], hi = c[3], scale = std::fabs(c[3]);
    for (int a = 0; a < 3; ++a) {
      const double x = c[a] * node.lo[a], y = c[a] * node.hi[a];
      lo += std::min(x, y);
      hi += std::max(x, y);
      scale += std::max(std::fabs(x), std::fabs(y));
    }
    const double margin = plane_margin[k] + kCullRelativeMargin * scale;
    if (hi < -margin) return 1;
    if (lo > margin) return 2;
    return 0;
  }

  // 1: every triangle of the subtree faces the culled way (see the header);
  // 2: every one faces the other way, so no descendant needs the test; 0.
  int FaceSide(const CullingMesh::Node& node) const {
    if (policy.face == CullFaceMode::kFrontAndBack) return 1;
    if (!node.cone_valid) return 0;
    // l: min over the box of -axis . g, h: its max, u: max |g|.
    double l = 0, h = 0, u2 = 0, scale = 0;
    for (int a = 0; a < 3; ++a) {
      const double g0 = face_sign * (eye[a] - eye[3] * node.lo[a]);
      const double g1 = face_sign * (eye[a] - eye[3] * node.hi[a]);
      l += std::min(-node.axis[a] * g0, -node.axis[a] * g1);
      h += std::max(-node.axis[a] * g0, -node.axis[a] * g1);
      u2 += std::max(g0 * g0, g1 * g1);
      scale += std::fabs(eye[a]) + std::fabs(eye[3] * node.lo[a]) +
               std::fabs(eye[3] * node.hi[a]);
    }
    const double spread =
        std::sqrt(u2) * node.sin_half_angle + kCullRelativeMargin * scale;
    if (l > spread) {
      return node.has_degenerate && policy.face != CullFaceMode::kBack ? 0 : 1;
    }
    if (-h > spread)
      return 2;  // axis . g > |g| sin: every normal faces the kept way
    return 0;
  }

  // planes_left: bit k set while plane k may still cut the subtree.
  void Visit(uint32_t index, unsigned planes_left, bool test_faces) {
    const CullingMesh::Node& node = mesh.nodes[index];
    if (node.triangle_first == node.triangle_end) return;
    ++result->nodes_visited;
    for (int k = 0; k < 6; ++k) {
      if (!(planes_left & (1u << k))) continue;
      const int side = Side(node, k);
      if (side == 1) return Drop(index, kDroppedByFrustum);
      if (side == 2) planes_left &= ~(1u << k);
    }
    if (test_faces) {
      const int side = FaceSide(node);
      if (side == 1) return Drop(index, kDroppedByBackFace);
      if (side == 2) test_faces = false;
    }
    if (node.subtree_end == index + 1 || (planes_left == 0 && !test_faces)) {
      return Keep(node);
    }
    bool any_child = false;
    for (uint32_t child = index + 1; child < node.subtree_end;
         child = mesh.nodes[child].subtree_end) {
      any_child = true;
      Visit(child, planes_left, test_faces);
    }
    VPSIM_CHECK(any_child);
  }
};

}  // namespace

CullingMesh BuildCullingMesh(const Octree& tree, const float* positions,
                             size_t stride_floats, const BoundingCube& cube,
                             const uint32_t* indices, size_t index_count) {
  CullingMesh mesh;
  const size_t node_count = tree.nodes.size();
  const size_t vertex_count = tree.order.size();
  mesh.nodes.resize(node_count);
  if (node_count == 0) return mesh;
  // Preorder: a node's subtree is the run of nodes up to the next node that
  // is not deeper.
  for (size_t i = node_count; i-- > 0;) {
    uint32_t end = uint32_t(i + 1);
    for (int32_t c : tree.nodes[i].children) {
      if (c >= 0) end = std::max(end, mesh.nodes[size_t(c)].subtree_end);
    }
    mesh.nodes[i].subtree_end = end;
  }
  std::vector<uint32_t> leaf_of(vertex_count, 0);
  for (size_t i = 0; i < node_count; ++i) {
    const OctreeNode& node = tree.nodes[i];
    if (!node.leaf()) continue;
    for (uint32_t p = node.first; p < node.first + node.count; ++p)
      leaf_of[p] = uint32_t(i);
  }
  const size_t triangles = index_count / 3;
  auto source = [&](size_t t, int k) -> uint32_t {
    const uint32_t v = indices != nullptr ? indices[3 * t + size_t(k)]
                                          : uint32_t(3 * t + size_t(k));
    VPSIM_CHECK(v < vertex_count);
    return v;
  };
  // Counting sort of the triangles by the leaf of their first vertex in
  // octree order.
  std::vector<uint32_t> offset(node_count + 1, 0);
  for (size_t t = 0; t < triangles; ++t) {
    const uint32_t first =
        std::min({tree.inverse[source(t, 0)], tree.inverse[source(t, 1)],
                  tree.inverse[source(t, 2)]});
    ++offset[leaf_of[first] + 1];
  }
  for (size_t i = 0; i < node_count; ++i) offset[i + 1] += offset[i];
  mesh.triangles.resize(3 * triangles);
  mesh.source_triangle.resize(triangles);
  mesh.slot_of_source.resize(triangles);
  {
    std::vector<uint32_t> cursor(offset.begin(), offset.end() - 1);
    for (size_t t = 0; t < triangles; ++t) {
      const uint32_t p[3] = {tree.inverse[source(t, 0)],
                             tree.inverse[source(t, 1)],
                             tree.inverse[source(t, 2)]};
      const uint32_t slot = cursor[leaf_of[std::min({p[0], p[1], p[2]})]]++;
      for (int k = 0; k < 3; ++k)
        mesh.triangles[3 * size_t(slot) + size_t(k)] = p[k];
      mesh.source_triangle[slot] = uint32_t(t);
      mesh.slot_of_source[t] = slot;
    }
  }
  // Leaves in node order, and each node's range of them.
  mesh.leaf_first.resize(node_count);
  mesh.leaf_end.resize(node_count);
  std::vector<uint32_t> leaf_number(node_count, UINT32_MAX);
  for (size_t i = 0; i < node_count; ++i) {
    mesh.leaf_first[i] = mesh.leaf_count;
    if (tree.nodes[i].leaf()) leaf_number[i] = mesh.leaf_count++;
  }
  for (size_t i = node_count; i-- > 0;) {
    uint32_t end = mesh.leaf_first[i] + (tree.nodes[i].leaf() ? 1 : 0);
    for (int32_t c : tree.nodes[i].children) {
      if (c >= 0) end = std::max(end, mesh.leaf_end[size_t(c)]);
    }
    mesh.leaf_end[i] = end;
  }
  mesh.by_source.resize(3 * triangles);
  mesh.leaf_of_source.resize(triangles);
  mesh.vertex_leaves_first.assign(vertex_count + 1, 0);
  for (size_t t = 0; t < triangles; ++t) {
    const uint32_t slot = mesh.slot_of_source[t];
    const uint32_t* p = &mesh.triangles[3 * size_t(slot)];
    mesh.leaf_of_source[t] = leaf_number[leaf_of[std::min({p[0], p[1], p[2]})]];
    for (int k = 0; k < 3; ++k) {
      mesh.by_source[3 * t + size_t(k)] = p[k];
      ++mesh.vertex_leaves_first[p[k] + 1];
    }
  }
  for (size_t p = 0; p < vertex_count; ++p) {
    mesh.vertex_leaves_first[p + 1] += mesh.vertex_leaves_first[p];
  }
  {
    std::vector<uint32_t> all(3 * triangles);
    std::vector<uint32_t> cursor(mesh.vertex_leaves_first.begin(),
                                 mesh.vertex_leaves_first.end() - 1);
    for (size_t t = 0; t < triangles; ++t) {
      for (int k = 0; k < 3; ++k)
        all[cursor[mesh.by_source[3 * t + size_t(k)]]++] =
            mesh.leaf_of_source[t];
    }
    // Sorted and unique per vertex, compacted in place.
    uint32_t out = 0;
    for (size_t p = 0; p < vertex_count; ++p) {
      const uint32_t b = mesh.vertex_leaves_first[p],
                     e = mesh.vertex_leaves_first[p + 1];
      std::sort(all.begin() + b, all.begin() + e);
      mesh.vertex_leaves_first[p] = out;
      for (uint32_t i = b; i < e; ++i) {
        if (i == b || all[i] != all[i - 1]) all[out++] = all[i];
      }
    }
    mesh.vertex_leaves_first[vertex_count] = out;
    all.resize(out);
    mesh.vertex_leaves = std::move(all);
  }
  mesh.leaf_node.resize(mesh.leaf_count);
  mesh.leaf_all_own.assign(mesh.leaf_count, 1);
  mesh.leaf_closed.assign(mesh.leaf_count, 1);
  for (size_t i = 0; i < node_count; ++i) {
    if (leaf_number[i] == UINT32_MAX) continue;
    const uint32_t l = leaf_number[i];
    mesh.leaf_node[l] = uint32_t(i);
    const OctreeNode& node = tree.nodes[i];
    for (uint32_t p = node.first; p < node.first + node.count; ++p) {
      bool own = false, foreign = false;
      for (uint32_t k = mesh.vertex_leaves_first[p];
           k < mesh.vertex_leaves_first[p + 1]; ++k) {
        (mesh.vertex_leaves[k] == l ? own : foreign) = true;
      }
      if (!own) mesh.leaf_all_own[l] = 0;
      if (foreign || !own) mesh.leaf_closed[l] = 0;
    }
  }
  // Per triangle: unit normal from the float positions (differences and
  // products of floats are exact in double, so n == 0 exactly when the
  // triangle is degenerate) and normalised vertices for the boxes.
  std::vector<double> normal(3 * triangles);
  std::vector<uint8_t> degenerate(triangles);
  std::vector<double> u(3 * vertex_count);
  for (size_t p = 0; p < vertex_count; ++p) {
    const float* q = positions + size_t(tree.order[p]) * stride_floats;
    for (int a = 0; a < 3; ++a) {
      u[3 * p + size_t(a)] = (double(q[a]) - cube.center[a]) / cube.half_extent;
    }
  }
  for (size_t s = 0; s < triangles; ++s) {
    const uint32_t* t = &mesh.triangles[3 * s];
    const float* q0 = positions + size_t(tree.order[t[0]]) * stride_floats;
    const float* q1 = positions + size_t(tree.order[t[1]]) * stride_floats;
    const float* q2 = positions + size_t(tree.order[t[2]]) * stride_floats;
    const double d1[3] = {double(q1[0]) - q0[0], double(q1[1]) - q0[1],
                          double(q1[2]) - q0[2]};
    const double d2[3] = {double(q2[0]) - q0[0], double(q2[1]) - q0[1],
                          double(q2[2]) - q0[2]};
    const double n[3] = {d1[1] * d2[2] - d1[2] * d2[1],
                         d1[2] * d2[0] - d1[0] * d2[2],
                         d1[0] * d2[1] - d1[1] * d2[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    degenerate[s] = len == 0;
    for (int a = 0; a < 3; ++a)
      normal[3 * s + size_t(a)] = len == 0 ? 0 : n[a] / len;
  }
  for (size_t i = 0; i < node_count; ++i) {
    CullingMesh::Node& node = mesh.nodes[i];
    node.triangle_first = offset[i];
    node.triangle_end = offset[node.subtree_end];
    for (int a = 0; a < 3; ++a) {
      node.lo[a] = INFINITY;
      node.hi[a] = -INFINITY;
    }
    double sum[3] = {0, 0, 0};
    size_t with_normal = 0;
    for (uint32_t s = node.triangle_first; s < node.triangle_end; ++s) {
      for (int k = 0; k < 3; ++k) {
        const double* p =
            &u[3 * size_t(mesh.triangles[3 * size_t(s) + size_t(k)])];
        for (int a = 0; a < 3; ++a) {
          node.lo[a] = std::min(node.lo[a], p[a]);
          node.hi[a] = std::max(node.hi[a], p[a]);
        }
      }
      if (degenerate[s]) {
        node.has_degenerate = true;
        continue;
      }
      ++with_normal;
      for (int a = 0; a < 3; ++a) sum[a] += normal[3 * size_t(s) + size_t(a)];
    }
    const double len =
        std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
    if (with_normal == 0 || !(len > 1e-6 * double(with_normal))) continue;
    for (int a = 0; a < 3; ++a) node.axis[a] = sum[a] / len;
    double min_cos = 1;
    for (uint32_t s = node.triangle_first; s < node.triangle_end; ++s) {
      if (degenerate[s]) continue;
      const double* n = &normal[3 * size_t(s)];
      min_cos = std::min(min_cos, n[0] * node.axis[0] + n[1] * node.axis[1] +
                                      n[2] * node.axis[2]);
    }
    // Widened for the rounding of the unit vectors (~1e-16 each).
    min_cos -= kCullRelativeMargin;
    if (min_cos <= kCullRelativeMargin)
      continue;  // 90 degrees or more: no cone
    node.sin_half_angle =
        std::sqrt(std::max(0.0, 1 - min_cos * min_cos)) + kCullRelativeMargin;
    node.cone_valid = true;
  }
  return mesh;
}

void ClipErrorBound(const double clip_from_normalized[16], int bits,
                    double error[4]) {
  const FixedTransform t = QuantizeTransform(clip_from_normalized, bits);
  const double lsb = kTransformErrorLsb * std::ldexp(1.0, -(bits - 1));
  for (int r = 0; r < 4; ++r) error[r] = std::ldexp(lsb, t.exponent[r]);
}

void CullNodes(const CullingMesh& mesh, const Octree& tree,
               const double clip_from_normalized[16],
               const double clip_error[4], const NodeCullingPolicy& policy,
               CullResult* result) {
  VPSIM_CHECK(mesh.nodes.size() == tree.nodes.size());
  result->verdict.assign(mesh.leaf_count, 0);
  result->all_kept = true;
  result->nodes_frustum = result->nodes_back_face = 0;
  result->triangles_frustum = result->triangles_back_face = 0;
  result->triangles_kept = 0;
  result->nodes_visited = 0;
  if (mesh.nodes.empty()) return;

  CullWalk walk{mesh, clip_from_normalized, policy, result, {}, {}, {}, 1.0};
  double row[4][4];
  for (int r = 0; r < 4; ++r) Row(clip_from_normalized, r, row[r]);
  for (int a = 0; a < 3; ++a) {
    for (int j = 0; j < 4; ++j) {
      walk.plane[2 * a][j] = row[3][j] + row[a][j];      // -w <= x
      walk.plane[2 * a + 1][j] = row[3][j] - row[a][j];  // x <= w
    }
    walk.plane_margin[2 * a] = walk.plane_margin[2 * a + 1] =
        clip_error[a] + clip_error[3];
  }
  Cross4(row[0], row[1], row[3], walk.eye);
  // Front faces have det > 0 for CCW (< 0 for CW); culling the back faces
  // drops det * front_sign < 0, culling the front ones det * front_sign > 0.
  const double front_sign = policy.front_is_ccw ? 1.0 : -1.0;
  walk.face_sign =
      policy.face == CullFaceMode::kFront ? -front_sign : front_sign;
  walk.Visit(0, policy.frustum ? 0x3fu : 0u, policy.back_face);
  if (result->all_kept) return;
  result->kept_before.resize(mesh.leaf_count + 1);
  uint32_t kept = 0;
  for (uint32_t l = 0; l < mesh.leaf_count; ++l) {
    result->kept_before[l] = kept;
    kept += result->verdict[l] == 0 ? 1 : 0;
  }
  result->kept_before[mesh.leaf_count] = kept;
}

double ClipOrientation(const double m[16], const double p0[3],
                       const double p1[3], const double p2[3]) {
  const double* p[3] = {p0, p1, p2};
  double c[3][3];  // per vertex: x, y, w
  const int rows[3] = {0, 1, 3};
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      const int r = rows[k];
      c[i][k] =
          m[r] * p[i][0] + m[4 + r] * p[i][1] + m[8 + r] * p[i][2] + m[12 + r];
    }
  }
  return Det3(c[0][0], c[0][1], c[0][2], c[1][0], c[1][1], c[1][2], c[2][0],
              c[2][1], c[2][2]);
}

NodeCuller::Outcome NodeCuller::Cull(const Octree& tree,
                                     const CullingSource& source,
                                     const double clip_from_normalized[16],
                                     const std::vector<PlannedRange>& ranges,
                                     const NodeCullingPolicy& policy,
                                     uint64_t whole_bytes, CulledDraw* out) {
  last_mesh_ = nullptr;
  if (!policy.any() || tree.nodes.empty() || ranges.empty())
    return Outcome::kNothingDropped;
  const CullingMesh* mesh = nullptr;
  if (source.indexed && source.buffer_id == 0) {
    scratch_mesh_ =
        BuildCullingMesh(tree, source.positions, source.stride_floats,
                         *source.cube, source.indices, source.index_count);
    mesh = &scratch_mesh_;
  } else {
    const auto key =
        std::make_tuple(source.buffer_id, source.first_index,
                        source.index_count, source.indexed ? 0 : tree.id);
    Kept& kept = meshes_[key];
    if (kept.mesh.nodes.empty() || kept.octree_id != tree.id ||
        kept.version != source.version) {
      kept.mesh = BuildCullingMesh(
          tree, source.positions, source.stride_floats, *source.cube,
          source.indexed ? source.indices : nullptr, source.index_count);
      kept.octree_id = tree.id;
      kept.version = source.version;
    }
    mesh = &kept.mesh;
  }
  int fewest_bits = 32;
  for (const PlannedRange& r : ranges)
    fewest_bits = std::min(fewest_bits, r.bits);
  double clip_error[4];
  ClipErrorBound(clip_from_normalized, fewest_bits, clip_error);
  CullNodes(*mesh, tree, clip_from_normalized, clip_error, policy, &result_);
  last_mesh_ = mesh;
  if (result_.all_kept) return Outcome::kNothingDropped;
  const size_t kept_indices = 3 * size_t(result_.triangles_kept);

  // The lower bound: kept leaves whose every vertex one of their own
  // triangles uses send all their vertices.
  {
    uint64_t surely = 0, bytes = 0;
    size_t range = 0;
    uint32_t in_range = 0;
    for (uint32_t l = 0; l < mesh->leaf_count; ++l) {
      const OctreeNode& node = tree.nodes[mesh->leaf_node[l]];
      while (ranges[range].first + ranges[range].count <= node.first) {
        if (in_range > 0)
          bytes += VertexBlockBytes(ranges[range].bits, in_range);
        in_range = 0;
        ++range;
      }
      if (result_.verdict[l] == 0 && mesh->leaf_all_own[l]) {
        in_range += node.count;
        surely += node.count;
      }
    }
    if (in_range > 0) bytes += VertexBlockBytes(ranges[range].bits, in_range);
    if (kept_indices > 0) {
      bytes += IndexBlockBytes(
          IndexBits(uint32_t(std::max<uint64_t>(surely, 1) - 1)), kept_indices);
    }
    if (bytes >= whole_bytes && !policy.even_if_costlier)
      return Outcome::kDeclined;
  }

  // Compact, leaf by leaf in octree order (every planned range is a union
  // of whole nodes, so each leaf lies in one).
  out->order.clear();
  out->ranges.clear();
  out->indices.clear();
  out->vertices_frustum = out->vertices_back_face = out->vertices_unreferenced =
      0;
  out->triangles_kept = result_.triangles_kept;
  out->order.reserve(tree.order.size());
  size_t range = 0;
  for (uint32_t l = 0; l < mesh->leaf_count; ++l) {
    const OctreeNode& node = tree.nodes[mesh->leaf_node[l]];
    while (range < ranges.size() &&
           ranges[range].first + ranges[range].count <= node.first) {
      ++range;
    }
    VPSIM_CHECK(range < ranges.size() && ranges[range].first <= node.first &&
                node.first + node.count <=
                    ranges[range].first + ranges[range].count);
    const uint32_t start = uint32_t(out->order.size());
    const uint8_t verdict = result_.verdict[l];
    if (verdict == 0 && mesh->leaf_all_own[l]) {
      out->order.insert(out->order.end(), tree.order.begin() + node.first,
                        tree.order.begin() + node.first + node.count);
    } else if (verdict != 0 && mesh->leaf_closed[l]) {
      (verdict == kDroppedByFrustum ? out->vertices_frustum
                                    : out->vertices_back_face) += node.count;
    } else {
      for (uint32_t p = node.first; p < node.first + node.count; ++p) {
        if (result_.KeepsVertex(*mesh, p)) {
          out->order.push_back(tree.order[p]);
          continue;
        }
        const uint8_t why = result_.VertexReason(*mesh, p);
        if (why == 0) {
          ++out->vertices_unreferenced;
        } else if (why == kDroppedByFrustum) {
          ++out->vertices_frustum;
        } else {
          ++out->vertices_back_face;
        }
      }
    }
    const uint32_t n = uint32_t(out->order.size()) - start;
    if (n == 0) continue;
    const int bits = ranges[range].bits;
    if (!out->ranges.empty() && out->ranges.back().bits == bits) {
      out->ranges.back().count += n;
    } else {
      out->ranges.push_back({start, n, bits});
    }
  }
  uint64_t bytes = 0;
  for (const PlannedRange& r : out->ranges)
    bytes += VertexBlockBytes(r.bits, r.count);
  if (kept_indices > 0) {
    bytes += IndexBlockBytes(IndexBits(uint32_t(out->order.size() - 1)),
                             kept_indices);
  }
  if (bytes >= whole_bytes && !policy.even_if_costlier)
    return Outcome::kDeclined;
  EmitIndices(*mesh, tree, out);
  return Outcome::kCulled;
}

void NodeCuller::EmitIndices(const CullingMesh& mesh, const Octree& tree,
                             CulledDraw* out) {
  sent_at_.resize(tree.order.size());
  for (uint32_t i = 0; i < uint32_t(out->order.size()); ++i) {
    sent_at_[tree.inverse[out->order[i]]] = i;
  }
  out->indices.resize(3 * size_t(result_.triangles_kept));
  uint32_t* next = out->indices.data();
  const uint32_t* tri = mesh.by_source.data();
  for (size_t t = 0; t < mesh.triangle_count(); ++t, tri += 3) {
    if (result_.verdict[mesh.leaf_of_source[t]] != 0) continue;
    next[0] = sent_at_[tri[0]];
    next[1] = sent_at_[tri[1]];
    next[2] = sent_at_[tri[2]];
    next += 3;
  }
  VPSIM_CHECK(next == out->indices.data() + out->indices.size());
}

}  // namespace vpsim
