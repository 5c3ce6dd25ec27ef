#include "analysis/reference_pipeline.h"

#include <algorithm>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec4.hpp>

#include "core/check.h"

namespace vpsim::analysis {

// The matrix builders below are GLM's. Only the explicit right-handed,
// [-1, 1]-depth variants (frustumRH_NO, orthoRH_NO) are used: they are GL's
// matrices whatever GLM_FORCE_DEPTH_ZERO_TO_ONE / GLM_FORCE_LEFT_HANDED another
// translation unit defines, whereas glm::frustum follows those macros. The
// tests check every builder against the GL 2.1 formulas written out by hand.

ReferencePipeline::ReferencePipeline()
    : modelview_(1, glm::dmat4(1.0)), projection_(1, glm::dmat4(1.0)) {}

std::vector<glm::dmat4>& ReferencePipeline::Current() {
  return mode_ == MatrixStack::kModelview ? modelview_ : projection_;
}

void ReferencePipeline::MatrixMode(MatrixStack mode) { mode_ = mode; }

void ReferencePipeline::LoadIdentity() { Current().back() = glm::dmat4(1.0); }

void ReferencePipeline::LoadMatrix(const double m[16]) {
  VPSIM_CHECK(m != nullptr);
  Current().back() = glm::make_mat4(m);  // GLM is column-major, like GL
}

void ReferencePipeline::LoadMatrix(const float m[16]) {
  VPSIM_CHECK(m != nullptr);
  // float -> double is exact: glLoadMatrixf's values, no rounding added.
  Current().back() = glm::dmat4(glm::make_mat4(m));
}

void ReferencePipeline::MultMatrix(const double m[16]) {
  VPSIM_CHECK(m != nullptr);
  Current().back() = Current().back() * glm::make_mat4(m);
}

void ReferencePipeline::MultMatrix(const float m[16]) {
  VPSIM_CHECK(m != nullptr);
  Current().back() = Current().back() * glm::dmat4(glm::make_mat4(m));
}

void ReferencePipeline::PushMatrix() {
  std::vector<glm::dmat4>& stack = Current();
  const glm::dmat4 top = stack.back();  // copy: push_back may reallocate
  stack.push_back(top);
}

void ReferencePipeline::PopMatrix() {
  std::vector<glm::dmat4>& stack = Current();
  // GL_STACK_UNDERFLOW: the driver must have rejected this pop.
  VPSIM_CHECK_MSG(stack.size() > 1, "PopMatrix on a stack of depth 1");
  stack.pop_back();
}

void ReferencePipeline::Translate(double x, double y, double z) {
  Current().back() = glm::translate(Current().back(), glm::dvec3(x, y, z));
}

void ReferencePipeline::Rotate(double angle_degrees, double x, double y,
                               double z) {
  const glm::dvec3 axis(x, y, z);
  if (axis == glm::dvec3(0.0)) return;  // see the header: no rotation
  // glm::rotate normalises the axis itself (matrix_transform.inl:
  // axis = normalize(v)) and builds the §2.11.2 matrix
  // R = u u^T + cos(theta) (I - u u^T) + sin(theta) S, then returns C * R.
  Current().back() =
      glm::rotate(Current().back(), glm::radians(angle_degrees), axis);
}

void ReferencePipeline::Scale(double x, double y, double z) {
  Current().back() = glm::scale(Current().back(), glm::dvec3(x, y, z));
}

void ReferencePipeline::Frustum(double l, double r, double b, double t,
                                double n, double f) {
  VPSIM_CHECK_MSG(n > 0 && f > 0 && n != f && l != r && b != t,
                  "Frustum arguments that GL rejects with GL_INVALID_VALUE");
  Current().back() = Current().back() * glm::frustumRH_NO(l, r, b, t, n, f);
}

void ReferencePipeline::Ortho(double l, double r, double b, double t, double n,
                              double f) {
  VPSIM_CHECK_MSG(n != f && l != r && b != t,
                  "Ortho arguments that GL rejects with GL_INVALID_VALUE");
  Current().back() = Current().back() * glm::orthoRH_NO(l, r, b, t, n, f);
}

void ReferencePipeline::Viewport(int x, int y, int width, int height) {
  VPSIM_CHECK_MSG(width >= 0 && height >= 0,
                  "negative viewport size (GL_INVALID_VALUE)");
  viewport_.x = x;
  viewport_.y = y;
  viewport_.width = width;
  viewport_.height = height;
}

void ReferencePipeline::DepthRange(double n, double f) {
  // GL 2.1 §2.11.1: "Each of n and f are clamped to lie within [0, 1]". This
  // is GL's own semantics, not a repair of bad data.
  viewport_.depth_near = std::clamp(n, 0.0, 1.0);
  viewport_.depth_far = std::clamp(f, 0.0, 1.0);
}

glm::dmat4 ReferencePipeline::ClipFromObject() const {
  return projection() * modelview();
}

void ReferencePipeline::Transform(const float* positions_xyz, size_t count,
                                  std::vector<WindowVertex>* out) const {
  VPSIM_CHECK(out != nullptr);
  VPSIM_CHECK(positions_xyz != nullptr || count == 0);
  out->resize(count);
  const glm::dmat4 clip_from_object = ClipFromObject();
  // §2.11.1: x_w = (p_x / 2) x_d + o_x with p_x = width, o_x = x + width / 2;
  // likewise y; z_w = ((f - n) / 2) z_d + (n + f) / 2.
  const double half_width = 0.5 * viewport_.width;
  const double half_height = 0.5 * viewport_.height;
  const double center_x = viewport_.x + half_width;
  const double center_y = viewport_.y + half_height;
  const double half_depth = 0.5 * (viewport_.depth_far - viewport_.depth_near);
  const double center_depth =
      0.5 * (viewport_.depth_near + viewport_.depth_far);
  for (size_t i = 0; i < count; ++i) {
    const float* p = positions_xyz + 3 * i;
    const glm::dvec4 object(p[0], p[1], p[2], 1.0);
    const glm::dvec4 clip = clip_from_object * object;
    WindowVertex& v = (*out)[i];
    v.w = clip.w;
    // §2.12: the view volume is -w_c <= x_c, y_c, z_c <= w_c. For w_c < 0
    // (behind the eye) these have no solution; w_c > 0 only adds the
    // exclusion of (0, 0, 0, 0), which satisfies them but has no projection.
    v.inside = clip.w > 0 && -clip.w <= clip.x && clip.x <= clip.w &&
               -clip.w <= clip.y && clip.y <= clip.w && -clip.w <= clip.z &&
               clip.z <= clip.w;
    if (clip.w == 0) {
      v.x = v.y = v.z = 0;
      v.ndc_x = v.ndc_y = v.ndc_z = 0;
      v.inside = false;
      continue;
    }
    v.ndc_x = clip.x / clip.w;
    v.ndc_y = clip.y / clip.w;
    v.ndc_z = clip.z / clip.w;
    v.x = half_width * v.ndc_x + center_x;
    v.y = half_height * v.ndc_y + center_y;
    v.z = half_depth * v.ndc_z + center_depth;
  }
}

}  // namespace vpsim::analysis
