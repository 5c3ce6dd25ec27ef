// The mesh and its per-vertex frame arrays as a vtkPolyData, shared by the
// .vtp export and the pictures (internal to viz/).
#ifndef VPSIM_VIZ_MESH_POLYDATA_H_
#define VPSIM_VIZ_MESH_POLYDATA_H_

#include <vtkPolyData.h>

#include "core/status.h"
#include "viz/frame_data.h"
#include "viz/frame_export.h"

namespace vpsim::viz {

// Fills `poly` (points in object coordinates, triangles as polys, the point
// arrays named in frame_export.h). Checks the sizes and indices.
Status BuildPolyData(const MeshView& mesh, const FrameVertexData& data,
                     vtkPolyData* poly);

}  // namespace vpsim::viz

#endif  // VPSIM_VIZ_MESH_POLYDATA_H_
