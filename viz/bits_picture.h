// A PNG of the mesh coloured by the bits per coordinate each vertex was sent
// with (issue 7; the picture the paper's Figure 9 histogram summarises),
// rendered off screen by VTK at the frame's own camera, with a colour bar.
//
// Colours: one flat colour per whole bit count from bits_min to bits_max,
// blue (fewest) to red (most) in HSV hue, the same for the same range on
// every machine; between vertices of different bits OpenGL interpolates
// the scalar across the triangle (through the colour table, so no colour
// outside the table appears). Vertices not sent (culled) are grey; the chip's
// clipped vertices keep their bits. Lit by VTK's headlight only for shape;
// the lighting is not the chip's.
// Where it stops: the rasteriser is VTK's (Mesa llvmpipe under Xvfb), not
// the chip's; positions are the client's, not the chip's output.
#ifndef VPSIM_VIZ_BITS_PICTURE_H_
#define VPSIM_VIZ_BITS_PICTURE_H_

#include <string>

#include "core/status.h"
#include "viz/frame_data.h"
#include "viz/frame_export.h"

namespace vpsim::viz {

struct PictureOptions {
  // Image size in pixels; 0: the camera's window size (so the framing is
  // the frame's). A different aspect from the camera's stretches the view.
  int width = 0, height = 0;
  // Colour-bar range in bits; both 0: the smallest and largest bits sent.
  int bits_min = 0, bits_max = 0;
  std::string title;  // drawn at the top; empty: none
};

// Writes png_path. Needs a display (viz/display.h): without one it returns
// an error with NoDisplayMessage and writes nothing. Bad sizes, ranges or
// mesh data are errors naming them.
Status RenderBitsPicture(const MeshView& mesh, const FrameVertexData& data,
                         const FrameCamera& camera,
                         const PictureOptions& options,
                         const std::string& png_path);

}  // namespace vpsim::viz

#endif  // VPSIM_VIZ_BITS_PICTURE_H_
