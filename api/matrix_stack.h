// GL's matrix stacks and the matrices of glTranslate, glRotate, glScale,
// glFrustum and glOrtho (OpenGL 2.1 spec §2.11.2), in double precision,
// column-major. The matrices are kept in full precision and handed to the
// driver each draw (§7.2).
#ifndef VPSIM_API_MATRIX_STACK_H_
#define VPSIM_API_MATRIX_STACK_H_

#include <array>
#include <cstddef>
#include <vector>

namespace vpsim {

using Matrix4 = std::array<double, 16>;  // column-major

Matrix4 IdentityMatrix();
Matrix4 Multiply(const Matrix4& a, const Matrix4& b);  // a * b
Matrix4 TranslationMatrix(double x, double y, double z);
// The axis is normalised; a zero axis gives the identity, as Mesa does (GL
// leaves it undefined).
Matrix4 RotationMatrix(double angle_degrees, double x, double y, double z);
Matrix4 ScaleMatrix(double x, double y, double z);
Matrix4 FrustumMatrix(double l, double r, double b, double t, double n, double f);
Matrix4 OrthoMatrix(double l, double r, double b, double t, double n, double f);

class MatrixStack {
 public:
  explicit MatrixStack(size_t max_depth) : max_depth_(max_depth), stack_{IdentityMatrix()} {}
  const Matrix4& top() const { return stack_.back(); }
  Matrix4& top() { return stack_.back(); }
  size_t depth() const { return stack_.size(); }
  size_t max_depth() const { return max_depth_; }
  bool Push();  // false: full (GL_STACK_OVERFLOW)
  bool Pop();   // false: one left (GL_STACK_UNDERFLOW)

 private:
  size_t max_depth_;
  std::vector<Matrix4> stack_;
};

}  // namespace vpsim

#endif  // VPSIM_API_MATRIX_STACK_H_
