// Gauss-Legendre rules: exactness for polynomials of degree 2n-1 and validation.
#include "engine/element/quadrature.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace ancf {
namespace {

// Round-off bound for sums of at most six terms of order one (absolute, dimensionless).
constexpr double kRoundoff = 1e-14;

TEST(GaussLegendre, IntegratesPolynomialsUpToDegree2nMinus1Exactly) {
  for (int n = 1; n <= kMaxGaussPoints; ++n) {
    const GaussRule1D rule = GaussLegendre(n);
    ASSERT_EQ(rule.points.size(), static_cast<std::size_t>(n));
    for (int degree = 0; degree <= 2 * n - 1; ++degree) {
      double sum = 0.0;
      for (int i = 0; i < n; ++i) sum += rule.weights[i] * std::pow(rule.points[i], degree);
      const double exact = (degree % 2 == 1) ? 0.0 : 2.0 / (degree + 1);
      EXPECT_NEAR(sum, exact, kRoundoff) << "n = " << n << ", degree = " << degree;
    }
    // Degree 2n is not integrated exactly: the rule really has n points.
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += rule.weights[i] * std::pow(rule.points[i], 2 * n);
    EXPECT_GT(std::abs(sum - 2.0 / (2 * n + 1)), 1e-6) << "n = " << n;
  }
}

TEST(GaussLegendre, PointsAreSortedAndSymmetric) {
  const GaussRule1D rule = GaussLegendre(4);
  EXPECT_NEAR(rule.points[0], -0.8611363115940526, kRoundoff);
  EXPECT_NEAR(rule.weights[0], 0.3478548451374538, kRoundoff);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(rule.points[i], -rule.points[3 - i], kRoundoff);
}

TEST(GaussLegendre, RejectsCountsOutsideOneToSix) {
  EXPECT_THROW(GaussLegendre(0), std::invalid_argument);
  EXPECT_THROW(GaussLegendre(7), std::invalid_argument);
  try {
    Validate(Quadrature{4, 0, 2});
    FAIL() << "ny = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ny = 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ancf
