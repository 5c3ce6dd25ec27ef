#include "viz/mesh_polydata.h"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSignedCharArray.h>
#include <vtkUnsignedCharArray.h>

#include <string>

namespace vpsim::viz {
namespace {

template <typename Array, typename T>
void AddArray(vtkPolyData* poly, const char* name,
              const std::vector<T>& values) {
  vtkNew<Array> a;
  a->SetName(name);
  a->SetNumberOfComponents(1);
  a->SetNumberOfTuples(vtkIdType(values.size()));
  for (size_t i = 0; i < values.size(); ++i)
    a->SetValue(vtkIdType(i), values[i]);
  poly->GetPointData()->AddArray(a);
}

}  // namespace

Status BuildPolyData(const MeshView& mesh, const FrameVertexData& data,
                     vtkPolyData* poly) {
  const size_t n = mesh.vertex_count;
  if (mesh.positions == nullptr && n > 0)
    return Status::Error("no vertex positions");
  if (mesh.index_count % 3 != 0) {
    return Status::Error(std::to_string(mesh.index_count) +
                         " indices is not a whole number of triangles");
  }
  if (data.bits.size() != n || data.planned_bits.size() != n ||
      data.error_px.size() != n || data.cull_reason.size() != n ||
      data.octree_level.size() != n) {
    return Status::Error("frame data has " + std::to_string(data.bits.size()) +
                         " vertices, the mesh " + std::to_string(n));
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(vtkIdType(n));
  for (size_t i = 0; i < n; ++i) {
    const float* p = mesh.positions + 3 * i;
    points->SetPoint(vtkIdType(i), p[0], p[1], p[2]);
  }
  // Triangles as one offsets + connectivity pair (VTK 9's cell array layout).
  const size_t triangles = mesh.index_count / 3;
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfTuples(vtkIdType(triangles + 1));
  connectivity->SetNumberOfTuples(vtkIdType(mesh.index_count));
  for (size_t i = 0; i < mesh.index_count; ++i) {
    if (mesh.indices[i] >= n) {
      return Status::Error("index " + std::to_string(i) + " is " +
                           std::to_string(mesh.indices[i]) + ", beyond the " +
                           std::to_string(n) + " vertices");
    }
    connectivity->SetValue(vtkIdType(i), vtkIdType(mesh.indices[i]));
  }
  for (size_t t = 0; t <= triangles; ++t)
    offsets->SetValue(vtkIdType(t), vtkIdType(3 * t));
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);
  poly->SetPoints(points);
  poly->SetPolys(polys);

  std::vector<uint8_t> culled(n);
  for (size_t i = 0; i < n; ++i) culled[i] = data.cull_reason[i] != 0 ? 1 : 0;
  AddArray<vtkFloatArray>(poly, "bits", data.bits);
  AddArray<vtkFloatArray>(poly, "planned_bits", data.planned_bits);
  AddArray<vtkFloatArray>(poly, "error_px", data.error_px);
  AddArray<vtkUnsignedCharArray>(poly, "culled", culled);
  AddArray<vtkUnsignedCharArray>(poly, "cull_reason", data.cull_reason);
  AddArray<vtkSignedCharArray>(poly, "octree_level", data.octree_level);
  poly->GetPointData()->SetActiveScalars("bits");
  return Status::Ok();
}

}  // namespace vpsim::viz
