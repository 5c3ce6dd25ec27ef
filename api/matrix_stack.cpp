#include "api/matrix_stack.h"

#include <cmath>
#include <numbers>

namespace vpsim {

Matrix4 IdentityMatrix() {
  return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
}

Matrix4 Multiply(const Matrix4& a, const Matrix4& b) {
  Matrix4 c{};
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += a[k * 4 + row] * b[col * 4 + k];
      c[col * 4 + row] = sum;
    }
  }
  return c;
}

Matrix4 TranslationMatrix(double x, double y, double z) {
  Matrix4 m = IdentityMatrix();
  m[12] = x;
  m[13] = y;
  m[14] = z;
  return m;
}

Matrix4 RotationMatrix(double angle_degrees, double x, double y, double z) {
  const double length = std::sqrt(x * x + y * y + z * z);
  if (length == 0) return IdentityMatrix();
  x /= length;
  y /= length;
  z /= length;
  const double radians = angle_degrees * std::numbers::pi / 180.0;
  const double c = std::cos(radians), s = std::sin(radians), t = 1 - c;
  // GL 2.1 §2.11.2, glRotate, written column by column.
  return {x * x * t + c,     y * x * t + z * s, x * z * t - y * s, 0,
          x * y * t - z * s, y * y * t + c,     y * z * t + x * s, 0,
          x * z * t + y * s, y * z * t - x * s, z * z * t + c,     0,
          0,                 0,                 0,                 1};
}

Matrix4 ScaleMatrix(double x, double y, double z) {
  Matrix4 m = IdentityMatrix();
  m[0] = x;
  m[5] = y;
  m[10] = z;
  return m;
}

Matrix4 FrustumMatrix(double l, double r, double b, double t, double n, double f) {
  Matrix4 m{};
  m[0] = 2 * n / (r - l);
  m[5] = 2 * n / (t - b);
  m[8] = (r + l) / (r - l);
  m[9] = (t + b) / (t - b);
  m[10] = -(f + n) / (f - n);
  m[11] = -1;
  m[14] = -2 * f * n / (f - n);
  return m;
}

Matrix4 OrthoMatrix(double l, double r, double b, double t, double n, double f) {
  Matrix4 m = IdentityMatrix();
  m[0] = 2 / (r - l);
  m[5] = 2 / (t - b);
  m[10] = -2 / (f - n);
  m[12] = -(r + l) / (r - l);
  m[13] = -(t + b) / (t - b);
  m[14] = -(f + n) / (f - n);
  return m;
}

bool MatrixStack::Push() {
  if (stack_.size() >= max_depth_) return false;
  stack_.push_back(stack_.back());
  return true;
}

bool MatrixStack::Pop() {
  if (stack_.size() <= 1) return false;
  stack_.pop_back();
  return true;
}

}  // namespace vpsim
