// The octree over a static vertex buffer (§4.1, §5.1): built once, in the
// buffer's normalised coordinates (its bounding cube is [-1, 1]^3), each node
// split at the centre of its cell (the "volume centroid" of §5.1). The
// vertices are permuted so that every node's vertices are one contiguous range
// of `order`; the planner walks the nodes each frame and gives every range its
// bits (§4.4).
#ifndef VPSIM_DRIVER_OCTREE_H_
#define VPSIM_DRIVER_OCTREE_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "driver/bounding_cube.h"

namespace vpsim {

struct OctreeNode {
  // Bounding box of the node's vertices, normalised coordinates. Tighter than
  // the cell, so the depth range the planner derives from it is too.
  float lo[3] = {0, 0, 0};
  float hi[3] = {0, 0, 0};
  uint32_t first = 0;  // range of Octree::order
  uint32_t count = 0;
  int32_t children[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
  uint8_t level = 0;   // root = 0
  bool leaf() const;
};

struct Octree {
  std::vector<OctreeNode> nodes;  // nodes[0] is the root
  std::vector<uint32_t> order;    // vertex ids, node ranges contiguous
  std::vector<uint32_t> inverse;  // inverse[order[i]] == i
  int depth = 0;                  // deepest level
  uint64_t id = 0;                // unique per build in the process
};

// Leaves hold at most max_leaf_vertices, or sit at max_depth. The positions
// are the buffer's (xyz, stride_floats apart); the cube normalises them.
Octree BuildOctree(const float* positions, size_t stride_floats, size_t count,
                   const BoundingCube& cube, uint32_t max_leaf_vertices = 64,
                   int max_depth = 16);

}  // namespace vpsim

#endif  // VPSIM_DRIVER_OCTREE_H_
