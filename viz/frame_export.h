// A frame as a VTK XML PolyData file (.vtp, opens in ParaView): the client's
// mesh, triangles as polys, in object coordinates, with one point-data array
// per FrameVertexData field (issue 7):
//   bits          float32  bits per coordinate sent (NaN: not sent; 32:
//   float32) planned_bits  float32  the driver's planned bits, culled vertices
//   too error_px      float32  screen error against the double reference,
//   pixels
//                          (NaN: not sent or clipped)
//   culled        uint8    1: not on screen (culled by the driver or clipped
//                          by the chip), 0: drawn
//   cull_reason   uint8    viz::CullReason: 0 kept, 1 frustum, 2 back face,
//                          3 clipped by the chip, 4 unreferenced
//   octree_level  int8     level of the node that planned it (root 0; -1:
//                          not planned per node)
// Binary, appended, uncompressed (vtkXMLPolyDataWriter), so the values are
// the bits in memory.
#ifndef VPSIM_VIZ_FRAME_EXPORT_H_
#define VPSIM_VIZ_FRAME_EXPORT_H_

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/status.h"
#include "viz/frame_data.h"

namespace vpsim::viz {

// The mesh: xyz per vertex and three indices per triangle (a trailing partial
// triangle is an error, as is an index beyond vertex_count).
struct MeshView {
  const float* positions = nullptr;
  size_t vertex_count = 0;
  const uint32_t* indices = nullptr;
  size_t index_count = 0;
};

// Writes `path`; data must have one entry per mesh vertex. An error names
// the path (a folder that does not exist, a full disk) or the bad argument.
Status WriteFrameVtp(const MeshView& mesh, const FrameVertexData& data,
                     const std::string& path);

}  // namespace vpsim::viz

#endif  // VPSIM_VIZ_FRAME_EXPORT_H_
