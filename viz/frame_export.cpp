#include "viz/frame_export.h"

#include <vtkErrorCode.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include "viz/mesh_polydata.h"

namespace vpsim::viz {

Status WriteFrameVtp(const MeshView& mesh, const FrameVertexData& data,
                     const std::string& path) {
  vtkNew<vtkPolyData> poly;
  if (Status s = BuildPolyData(mesh, data, poly); !s.ok()) {
    return Status::Error("vtp " + path + ": " + s.message());
  }
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(poly);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();  // raw binary, not base64
  writer->SetCompressorTypeToNone();
  if (writer->Write() != 1) {
    return Status::Error("vtp " + path + ": cannot write: " +
                         vtkErrorCode::GetStringFromErrorCode(writer->GetErrorCode()));
  }
  return Status::Ok();
}

}  // namespace vpsim::viz
