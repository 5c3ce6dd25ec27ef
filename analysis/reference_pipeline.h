// The exact reference every chip result is measured against (DESIGN.md,
// "Accuracy contract"): OpenGL 1.x fixed-function vertex transformation in
// double precision, written independently of the driver and the chip so that a
// shared mistake cannot hide.
//
// It mirrors the GL calls (glMatrixMode, glLoadMatrix, glRotate, glFrustum,
// glViewport, ...) so a trace or a test can issue the same sequence to it and
// to the chip. Formulas follow the OpenGL 2.1 specification, §2.11 ("Coordinate
// Transformations"); section numbers below refer to it.
//
// Contract:
//  - The calls are assumed valid: the driver has already turned bad calls into
//    GL errors and dropped them, so a bad call reaching this class (popping an
//    empty stack, glFrustum with n <= 0, a negative viewport size) is a bug in
//    vpsim and fails a VPSIM_CHECK.
//  - Matrices are double precision and are never rounded to float, so the
//    reference carries no error of its own beyond double rounding (~1e-16
//    relative), far below anything the chip's fixed point can reach.
//  - Stacks are unbounded: GL_STACK_OVERFLOW is the driver's to raise, at the
//    depths it advertises (GL 2.1 requires at least 32 modelview and 2
//    projection entries); the reference must never reject what the driver
//    accepted.
//  - Not modelled: the texture matrix, clip planes (glClipPlane), and the
//    implementation clamp of the viewport to GL_MAX_VIEWPORT_DIMS.
#ifndef VPSIM_ANALYSIS_REFERENCE_PIPELINE_H_
#define VPSIM_ANALYSIS_REFERENCE_PIPELINE_H_

#include <cstddef>
#include <glm/mat4x4.hpp>
#include <vector>

namespace vpsim::analysis {

// Which stack the matrix calls act on (GL_MODELVIEW, GL_PROJECTION).
enum class MatrixStack { kModelview, kProjection };

// glViewport and glDepthRange state, as GL 2.1 §2.11.1 defines it.
struct ViewportState {
  int x = 0, y = 0;           // lower-left corner, pixels
  int width = 0, height = 0;  // pixels; GL's initial value is the window size,
                              // the reference has no window: call Viewport()
  double depth_near = 0.0, depth_far = 1.0;  // window depth, clamped to [0, 1]
};

// One transformed vertex.
struct WindowVertex {
  // Window coordinates (§2.11.1): x, y in pixels, z in depth-range units.
  double x = 0, y = 0, z = 0;
  // Clip-space w: the eye-space distance along -z for a perspective projection.
  double w = 0;
  // Normalised device coordinates (clip / w). Kept beside the window values so
  // that clip-plane proximity and object-space error do not have to invert the
  // viewport, which loses z entirely when depth_near == depth_far.
  double ndc_x = 0, ndc_y = 0, ndc_z = 0;
  // Inside the view volume (§2.12): -w <= x_c, y_c, z_c <= w and w > 0. The
  // bounds are inclusive: a vertex exactly on a clip plane is inside.
  bool inside = false;
};

class ReferencePipeline {
 public:
  // GL's initial state: both stacks hold one identity matrix, the mode is
  // kModelview, the depth range is [0, 1] and the viewport is empty.
  ReferencePipeline();

  void MatrixMode(MatrixStack mode);
  void LoadIdentity();
  // m is column-major, as GL's glLoadMatrix{d,f}: m[12..14] is the translation.
  void LoadMatrix(const double m[16]);
  void LoadMatrix(const float m[16]);
  // C = C * M (§2.11.2): the new matrix acts on vertices first.
  void MultMatrix(const double m[16]);
  void MultMatrix(const float m[16]);
  void PushMatrix();
  void PopMatrix();  // CHECKs that the current stack has more than one entry
  void Translate(double x, double y, double z);
  // angle_degrees counter-clockwise about the axis from the origin through
  // (x, y, z), looking down the axis towards the origin; the axis is
  // normalised (§2.11.2). A zero axis leaves the matrix unchanged: the
  // spec divides by |v| and says nothing, Mesa does the same.
  void Rotate(double angle_degrees, double x, double y, double z);
  void Scale(double x, double y, double z);
  // CHECKs n > 0, f > 0, n != f, l != r, b != t (GL_INVALID_VALUE otherwise).
  void Frustum(double l, double r, double b, double t, double n, double f);
  // CHECKs n != f, l != r, b != t (GL_INVALID_VALUE otherwise).
  void Ortho(double l, double r, double b, double t, double n, double f);
  // CHECKs width >= 0 and height >= 0 (GL_INVALID_VALUE otherwise).
  void Viewport(int x, int y, int width, int height);
  // n and f are clamped to [0, 1] as GL 2.1 §2.11.1 requires; n > f is legal.
  void DepthRange(double n, double f);

  MatrixStack matrix_mode() const { return mode_; }
  const glm::dmat4& modelview() const { return modelview_.back(); }
  const glm::dmat4& projection() const { return projection_.back(); }
  // P * MV: clip coordinates from object coordinates.
  glm::dmat4 ClipFromObject() const;
  const ViewportState& viewport() const { return viewport_; }

  // positions_xyz holds count vertices x, y, z (object coordinates, w = 1).
  // *out is resized to count and overwritten. A vertex with w_c == 0 has no
  // NDC or window position: those are set to 0 (never NaN or inf) and it is
  // outside. Any other outside vertex still gets its window values, so a
  // caller can see how far off-screen it went.
  void Transform(const float* positions_xyz, size_t count,
                 std::vector<WindowVertex>* out) const;

 private:
  std::vector<glm::dmat4>& Current();

  MatrixStack mode_ = MatrixStack::kModelview;
  std::vector<glm::dmat4> modelview_;  // back() is the top of the stack
  std::vector<glm::dmat4> projection_;
  ViewportState viewport_;
};

}  // namespace vpsim::analysis

#endif  // VPSIM_ANALYSIS_REFERENCE_PIPELINE_H_
