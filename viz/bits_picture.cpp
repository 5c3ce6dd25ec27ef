#include "viz/bits_picture.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "viz/display.h"
#include "viz/mesh_polydata.h"
#include "viz/png_output.h"

namespace vpsim::viz {

Status RenderBitsPicture(const MeshView& mesh, const FrameVertexData& data,
                         const FrameCamera& camera,
                         const PictureOptions& options,
                         const std::string& png_path) {
  const std::string what = "bits picture " + png_path + ": ";
  const int width = options.width > 0 ? options.width : camera.width;
  const int height = options.height > 0 ? options.height : camera.height;
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    return Status::Error(what + "size " + std::to_string(width) + "x" +
                         std::to_string(height) + " (1..16384 each)");
  }
  int lo = options.bits_min, hi = options.bits_max;
  if (lo == 0 && hi == 0) {
    lo = 32;
    hi = 0;
    for (float b : data.bits) {
      if (std::isnan(b)) continue;
      lo = std::min(lo, int(b));
      hi = std::max(hi, int(b));
    }
    if (hi < lo) lo = hi = 32;  // nothing sent: an all-grey picture
  }
  if (lo < 1 || hi > 32 || lo > hi) {
    return Status::Error(what + "bits range [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "] (within [1, 32], min <= max)");
  }
  // glFrustum's form (column-major): only x, y scaled and shifted, -z into w.
  const double* p = camera.projection;
  const bool frustum = p[1] == 0 && p[2] == 0 && p[3] == 0 && p[4] == 0 &&
                       p[6] == 0 && p[7] == 0 && p[11] == -1 && p[12] == 0 &&
                       p[13] == 0 && p[15] == 0 && p[0] > 0 && p[5] > 0 &&
                       p[14] < 0 && p[10] < -1;
  if (!frustum) {
    return Status::Error(what +
                         "the camera's projection is not a perspective frustum "
                         "(glFrustum's form); other projections are not drawn");
  }
  // The image's aspect must be the frustum's, or the picture is stretched.
  const double aspect = p[5] / p[0];
  if (std::fabs(aspect * height / width - 1.0) > 1e-9) {
    return Status::Error(
        what + "size " + std::to_string(width) + "x" + std::to_string(height) +
        " does not have the frustum's aspect " + std::to_string(aspect));
  }
  std::string why;
  if (!DisplayAvailable(&why))
    return Status::Error(what + NoDisplayMessage(why));

  vtkNew<vtkPolyData> poly;
  if (Status s = BuildPolyData(mesh, data, poly); !s.ok())
    return Status::Error(what + s.message());

  // One table entry per whole bit count; the range is widened by half a bit
  // each side so that count b maps to the middle of its entry.
  const int entries = hi - lo + 1;
  vtkNew<vtkLookupTable> table;
  table->SetNumberOfTableValues(entries);
  table->SetTableRange(lo - 0.5, hi + 0.5);
  for (int i = 0; i < entries; ++i) {
    const double t = entries == 1 ? 1.0 : double(i) / (entries - 1);
    double rgb[3];
    vtkMath::HSVToRGB(0.6667 * (1.0 - t), 0.85, 0.95, &rgb[0], &rgb[1],
                      &rgb[2]);
    table->SetTableValue(i, rgb[0], rgb[1], rgb[2], 1.0);
  }
  table->SetNanColor(0.55, 0.55, 0.55, 1.0);
  table->SetUseBelowRangeColor(0);
  table->SetUseAboveRangeColor(0);

  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectColorArray("bits");
  mapper->SetLookupTable(table);
  mapper->SetScalarRange(lo - 0.5, hi + 0.5);
  mapper->SetColorModeToMapScalars();
  mapper->ScalarVisibilityOn();
  mapper->InterpolateScalarsBeforeMappingOn();

  // Object to eye by the frame's modelview; the camera sits at the eye with
  // the frame's projection, so the picture is framed as the frame was.
  vtkNew<vtkMatrix4x4> modelview, projection;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      modelview->SetElement(r, c, camera.modelview[4 * c + r]);
      projection->SetElement(r, c, camera.projection[4 * c + r]);
    }
  }
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->SetUserMatrix(modelview);

  vtkNew<vtkRenderer> renderer;
  renderer->AddActor(actor);
  renderer->SetBackground(1.0, 1.0, 1.0);
  vtkCamera* cam = renderer->GetActiveCamera();
  // Eye space: the modelview (the actor's matrix) already took the mesh there.
  cam->SetPosition(0, 0, 0);
  cam->SetFocalPoint(0, 0, -1);
  cam->SetViewUp(0, 1, 0);
  // The frustum as VTK's camera takes it: vertical view angle, window centre
  // (an off-centre frustum) and clipping range; VTK takes the aspect from
  // the image. (An explicit projection matrix, vtkCamera's
  // UseExplicitProjectionTransformMatrix, drew the mesh at twice the size
  // in VTK 9.1 here.)
  cam->SetViewAngle(2.0 * std::atan(1.0 / p[5]) * 180.0 / std::numbers::pi);
  cam->SetWindowCenter(p[8], p[9]);
  cam->SetClippingRange(p[14] / (p[10] - 1.0), p[14] / (p[10] + 1.0));

  vtkNew<vtkScalarBarActor> bar;
  bar->SetLookupTable(table);
  bar->SetTitle("bits per\ncoordinate");
  // Labels at the whole bit counts, the middles of their colours (evenly
  // spaced labels would sit at the half-bit ends of the range); at most 12.
  vtkNew<vtkDoubleArray> labels;
  const int step = (entries + 11) / 12;
  for (int b = lo; b <= hi; b += step) labels->InsertNextValue(b);
  bar->SetCustomLabels(labels);
  bar->SetUseCustomLabels(true);
  bar->SetLabelFormat("%.0f");
  bar->SetMaximumNumberOfColors(entries);
  bar->SetPosition(0.80, 0.06);
  bar->SetWidth(0.18);
  bar->SetHeight(0.80);
  bar->UnconstrainedFontSizeOn();
  const int font = std::max(10, height / 48);
  for (vtkTextProperty* text :
       {bar->GetTitleTextProperty(), bar->GetLabelTextProperty()}) {
    text->SetColor(0, 0, 0);
    text->SetFontSize(font);
    text->ShadowOff();
    text->ItalicOff();
  }
  renderer->AddViewProp(bar);
  vtkNew<vtkTextActor> title;
  if (!options.title.empty()) {
    title->SetInput(options.title.c_str());
    title->GetTextProperty()->SetColor(0, 0, 0);
    title->GetTextProperty()->SetFontSize(font);
    title->SetDisplayPosition(font / 2, height - 2 * font);
    renderer->AddViewProp(title);
  }

  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);  // same pixels run to run
  window->SetSize(width, height);
  window->AddRenderer(renderer);
  window->Render();
  return WriteWindowPng(window, png_path, what);
}

}  // namespace vpsim::viz
