// One rasteriser for both images of the image-space error (the paper's §8,
// Table 1 "e_rms (image space)"): Mesa's, through OSMesa (llvmpipe or
// softpipe, off screen, no display). The chip's output and the double
// reference are drawn with the same calls into the same kind of buffer, so
// any difference between the two pictures comes from the vertices alone.
//
// What is drawn: pre-transformed window-space triangles, i.e. window x, y in
// pixels and window z in [0, 1] (VPoutputvertex, analysis::WindowVertex) under
// glOrtho(0, W, 0, H, 0, -1), which maps z_window to depth z_window exactly;
// smooth (Gouraud) shading of per-vertex RGB, depth test GL_LESS on a 24-bit
// depth buffer cleared to 1, black background, no lighting, no dithering, no
// blending. The buffer is 8 bits per channel (RGBA, GL_UNSIGNED_BYTE): what a
// display shows, as the paper's images were. Row 0 is the bottom row (GL).
//
// Why dlopen, not a link: VTK (analysis pictures) links libGL, and libOSMesa
// exports the same gl* entry points; linking both into one program would bind
// each gl* call to whichever library comes first, breaking one of them. So
// libOSMesa is loaded at run time with RTLD_LOCAL (its symbols stay out of
// the global scope) and RTLD_DEEPBIND (its own references resolve inside it
// first), and every gl function is taken through OSMesaGetProcAddress, never
// by name from the global scope. AddressSanitizer refuses RTLD_DEEPBIND
// (it would bypass its interceptors), so sanitizer builds load with
// RTLD_LOCAL alone; Mesa's internal calls go through its own dispatch table
// either way. The library is loaded once per process and never unloaded
// (Mesa's worker threads outlive a context). One more thing the two share:
// Mesa's GLX driver (what VTK renders through under Xvfb) and OSMesa use the
// same libglapi, whose "current context" is per thread; Draw() therefore
// makes its context current only while it draws and releases it before
// returning. A VTK window made current before a Draw() and drawn into after
// it, on the same thread, must be made current again (VTK's windows in viz/
// are made and drawn within one call, so they are).
//
// Where the model stops being accurate: Mesa snaps vertices to its sub-pixel
// grid (8 bits in llvmpipe) and interpolates colour in float, so two
// vertices closer than 1/256 pixel rasterise alike; depth is 24-bit. Both
// images share these limits.
#ifndef VPSIM_ANALYSIS_OSMESA_RASTERISER_H_
#define VPSIM_ANALYSIS_OSMESA_RASTERISER_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace vpsim::analysis {

// One vertex of a window-space triangle.
struct RasterVertex {
  double x = 0, y = 0;  // window coordinates, pixels
  double z = 0;         // window depth, [0, 1]
  double rgb[3] = {0, 0, 0};  // colour, [0, 1] per channel
};

class OsmesaRasteriser {
 public:
  // A width x height RGBA8 context (1 <= width, height <= 16384). nullptr,
  // with *why_not saying why (libOSMesa missing, a gl function missing, the
  // context refused), when Mesa cannot rasterise here.
  static std::unique_ptr<OsmesaRasteriser> Create(int width, int height,
                                                  std::string* why_not);
  ~OsmesaRasteriser();
  OsmesaRasteriser(const OsmesaRasteriser&) = delete;
  OsmesaRasteriser& operator=(const OsmesaRasteriser&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  // Clears to black and depth 1 and draws the triangles (three indices per
  // triangle into vertices; CHECKs indices.size() % 3 == 0 and every index <
  // vertices.size()). *rgba8 becomes width * height * 4 bytes, bottom row
  // first. Makes the context current on the calling thread.
  void Draw(const std::vector<RasterVertex>& vertices,
            const std::vector<uint32_t>& indices, std::vector<uint8_t>* rgba8);

 private:
  struct Gl;  // the OSMesa and gl entry points
  OsmesaRasteriser(int width, int height, std::unique_ptr<Gl> gl, void* context);

  int width_, height_;
  std::unique_ptr<Gl> gl_;
  void* context_;  // OSMesaContext
  std::vector<uint8_t> buffer_;  // the colour buffer OSMesa renders into
};

}  // namespace vpsim::analysis

#endif  // VPSIM_ANALYSIS_OSMESA_RASTERISER_H_
