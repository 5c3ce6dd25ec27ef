#include "viz/frame_export.h"

#include <vtkErrorCode.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "viz/mesh_polydata.h"

namespace vpsim::viz {

Status WriteFrameVtp(const MeshView& mesh, const FrameVertexData& data,
                     const std::string& path) {
  vtkNew<vtkPolyData> poly;
  if (Status s = BuildPolyData(mesh, data, poly); !s.ok()) {
    return Status::Error("vtp " + path + ": " + s.message());
  }
  // The writer reports a file it cannot open through VTK's output window
  // and still returns success; open it here first so the error names the
  // path and the reason.
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fclose(f);
  } else {
    return Status::Error("vtp " + path +
                         ": cannot write: " + std::strerror(errno));
  }
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(poly);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();  // raw binary, not base64
  writer->SetCompressorTypeToNone();
  if (writer->Write() != 1 || writer->GetErrorCode() != vtkErrorCode::NoError) {
    return Status::Error(
        "vtp " + path + ": cannot write: " +
        vtkErrorCode::GetStringFromErrorCode(writer->GetErrorCode()));
  }
  return Status::Ok();
}

}  // namespace vpsim::viz
