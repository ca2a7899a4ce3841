// Gauss-Legendre quadrature rules: 1-D rules by Newton iteration on the Legendre polynomial
// (exact for polynomials of degree 2n-1), and the tensor-product rule of the element.
#pragma once

#include <vector>

namespace ancf {

inline constexpr int kMaxGaussPoints = 6;

struct GaussRule1D {
  std::vector<double> points;   // on [-1, 1]
  std::vector<double> weights;  // sum to 2
};

// n-point Gauss-Legendre rule on [-1, 1], 1 <= n <= kMaxGaussPoints.
GaussRule1D GaussLegendre(int n);

// Points per direction of the element's tensor-product rule: nx along the beam axis (xi),
// ny across y (eta), nz across z (zeta). Default 4 x 2 x 2, the paper's rule.
struct Quadrature {
  int nx = 4;
  int ny = 2;
  int nz = 2;
};

// Throw InvalidParameter (key "quadrature[d]") unless each count is in [1, kMaxGaussPoints].
void Validate(const Quadrature& q);

}  // namespace ancf
