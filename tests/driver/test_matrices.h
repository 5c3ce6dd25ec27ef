// Column-major 4x4 matrices for the driver tests, written out independently of
// the API's (api/matrix_stack.cpp). The product sums in the driver's order
// (driver.cpp), so a product computed here is bit-identical to the driver's.
#ifndef VPSIM_TESTS_DRIVER_TEST_MATRICES_H_
#define VPSIM_TESTS_DRIVER_TEST_MATRICES_H_

namespace vpsim::testing_matrices {

struct Mat {
  double m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
};

inline Mat operator*(const Mat& a, const Mat& b) {
  Mat c;
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += a.m[k * 4 + row] * b.m[col * 4 + k];
      c.m[col * 4 + row] = sum;
    }
  }
  return c;
}

// glFrustum.
inline Mat Frustum(double l, double r, double b, double t, double n, double f) {
  Mat p;
  for (double& v : p.m) v = 0;
  p.m[0] = 2 * n / (r - l);
  p.m[5] = 2 * n / (t - b);
  p.m[8] = (r + l) / (r - l);
  p.m[9] = (t + b) / (t - b);
  p.m[10] = -(f + n) / (f - n);
  p.m[11] = -1;
  p.m[14] = -2 * f * n / (f - n);
  return p;
}

inline Mat Translate(double x, double y, double z) {
  Mat t;
  t.m[12] = x;
  t.m[13] = y;
  t.m[14] = z;
  return t;
}

}  // namespace vpsim::testing_matrices

#endif  // VPSIM_TESTS_DRIVER_TEST_MATRICES_H_
