#include "driver/octree.h"

#include <algorithm>
#include <array>
#include <atomic>

#include "core/check.h"

namespace vpsim {

bool OctreeNode::leaf() const {
  for (int32_t c : children) {
    if (c >= 0) return false;
  }
  return true;
}

namespace {

struct Builder {
  const std::vector<std::array<float, 3>>& u;  // normalised positions
  uint32_t max_leaf;
  int max_depth;
  Octree* tree;
  std::vector<uint32_t> scratch;

  // Builds the node for order[first, first + count) in the cell of centre
  // `c` and half size `h`; returns its index.
  int32_t Build(uint32_t first, uint32_t count, const float c[3], float h,
                int level) {
    const int32_t index = int32_t(tree->nodes.size());
    tree->nodes.emplace_back();
    {
      OctreeNode& node = tree->nodes.back();
      node.first = first;
      node.count = count;
      node.level = uint8_t(level);
      for (int a = 0; a < 3; ++a) {
        node.lo[a] = 1e30f;
        node.hi[a] = -1e30f;
      }
      for (uint32_t i = first; i < first + count; ++i) {
        const auto& p = u[tree->order[i]];
        for (int a = 0; a < 3; ++a) {
          node.lo[a] = std::min(node.lo[a], p[a]);
          node.hi[a] = std::max(node.hi[a], p[a]);
        }
      }
    }
    tree->depth = std::max(tree->depth, level);
    if (count <= max_leaf || level >= max_depth) return index;

    // Split at the cell centre: a stable partition into the 8 octants.
    uint32_t octant_count[8] = {};
    auto octant = [&](uint32_t v) {
      const auto& p = u[v];
      return (p[0] >= c[0] ? 1 : 0) | (p[1] >= c[1] ? 2 : 0) | (p[2] >= c[2] ? 4 : 0);
    };
    for (uint32_t i = first; i < first + count; ++i) ++octant_count[octant(tree->order[i])];
    uint32_t start[8];
    uint32_t running = first;
    for (int o = 0; o < 8; ++o) {
      start[o] = running;
      running += octant_count[o];
    }
    scratch.resize(count);
    uint32_t cursor[8];
    std::copy(start, start + 8, cursor);
    for (uint32_t i = first; i < first + count; ++i) {
      const uint32_t v = tree->order[i];
      scratch[cursor[octant(v)]++ - first] = v;
    }
    std::copy(scratch.begin(), scratch.begin() + count, tree->order.begin() + first);
    for (int o = 0; o < 8; ++o) {
      if (octant_count[o] == 0) continue;
      const float half = h * 0.5f;
      const float child_c[3] = {c[0] + (o & 1 ? half : -half), c[1] + (o & 2 ? half : -half),
                                c[2] + (o & 4 ? half : -half)};
      const int32_t child = Build(start[o], octant_count[o], child_c, half, level + 1);
      tree->nodes[size_t(index)].children[o] = child;
    }
    return index;
  }
};

}  // namespace

Octree BuildOctree(const float* positions, size_t stride_floats, size_t count,
                   const BoundingCube& cube, uint32_t max_leaf_vertices, int max_depth) {
  VPSIM_CHECK(max_leaf_vertices >= 1 && max_depth >= 0);
  std::vector<std::array<float, 3>> u(count);
  for (size_t i = 0; i < count; ++i) {
    for (int a = 0; a < 3; ++a) {
      u[i][a] = float((double(positions[i * stride_floats + a]) - cube.center[a]) /
                      cube.half_extent);
    }
  }
  static std::atomic<uint64_t> next_id{1};
  Octree tree;
  tree.id = next_id++;
  tree.order.resize(count);
  for (size_t i = 0; i < count; ++i) tree.order[i] = uint32_t(i);
  if (count == 0) return tree;
  Builder builder{u, max_leaf_vertices, max_depth, &tree, {}};
  const float centre[3] = {0, 0, 0};
  builder.Build(0, uint32_t(count), centre, 1.0f, 0);
  tree.inverse.resize(count);
  for (uint32_t i = 0; i < uint32_t(count); ++i) tree.inverse[tree.order[i]] = i;
  return tree;
}

}  // namespace vpsim
