#include "viz/png_output.h"

#include <vtkErrorCode.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkWindowToImageFilter.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace vpsim::viz {

Status WriteWindowPng(vtkRenderWindow* window, const std::string& path,
                      const std::string& what) {
  // vtkPNGWriter reports a file it cannot open through VTK's output window
  // only; open it here first so the error names the path and the reason.
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fclose(f);
  } else {
    return Status::Error(what + "cannot write " + path + ": " +
                         std::strerror(errno));
  }
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  if (writer->GetErrorCode() != vtkErrorCode::NoError) {
    return Status::Error(
        what + "writing " + path + " failed: " +
        vtkErrorCode::GetStringFromErrorCode(writer->GetErrorCode()));
  }
  return Status::Ok();
}

}  // namespace vpsim::viz
