// Gauss-Legendre nodes as roots of P_n (Newton from the Chebyshev-like initial guess
// cos(pi (i + 3/4) / (n + 1/2))), weights 2 / ((1 - x^2) P_n'(x)^2).
#include "engine/element/quadrature.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "engine/base/errors.hpp"

namespace ancf {

GaussRule1D GaussLegendre(int n) {
  if (n < 1 || n > kMaxGaussPoints) {
    throw std::invalid_argument("Gauss points = " + std::to_string(n) + ": must be in [1, " +
                                std::to_string(kMaxGaussPoints) + "]");
  }
  GaussRule1D rule;
  rule.points.resize(n);
  rule.weights.resize(n);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    // Newton on P_n(x) = 0; the three-term recurrence gives P_n and P_n'.
    for (int iter = 0; iter < 100; ++iter) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    rule.points[n - 1 - i] = x;
    rule.weights[n - 1 - i] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
  return rule;
}

void Validate(const Quadrature& q) {
  const int counts[3] = {q.nx, q.ny, q.nz};
  const char* names[3] = {"nx", "ny", "nz"};
  for (int d = 0; d < 3; ++d) {
    if (counts[d] < 1 || counts[d] > kMaxGaussPoints) {
      // Key "quadrature[d]": the model file's array entry.
      throw InvalidParameter("quadrature[" + std::to_string(d) + "]",
                             std::string("quadrature ") + names[d] + " = " + std::to_string(counts[d]) +
                                 " points: must be in [1, " + std::to_string(kMaxGaussPoints) + "]");
    }
  }
}

}  // namespace ancf
