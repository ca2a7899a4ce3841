// Shape functions: S(X) e0 reproduces the reference body, partition of unity, parametric
// derivatives against finite differences, the published model-II slope derivatives.
#include "engine/element/shape_functions.hpp"

#include <random>

#include <gtest/gtest.h>

#include "test/support/element_fixtures.hpp"

namespace ancf {
namespace {

// Round-off bound for coordinates of order 1 m (absolute, m).
constexpr double kPositionRoundoff = 1e-14;
// Central-difference step in the parametric coordinates and its error bound (h^2 times third
// derivatives of order l, plus round-off eps/h): absolute, in m.
constexpr double kFdStep = 1e-6;
constexpr double kFdTolerance = 1e-8;

Vec3 Map(const Vec24& e0, const ShapeAt& shape) { return AsNodalVectors(e0) * shape.s; }

TEST(ShapeFunctions, ReproduceTheReferenceBodyAtRandomPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uxi(0.0, 1.0), ue(-0.5, 0.5);
  const Section sec = test::PaperSection();
  const double l = 0.75;
  const Mat3 R = test::RandomRotation(rng);
  const Vec3 o(0.3, -0.2, 1.1);
  const Vec24 e0 = test::StraightReference(l, o, R);
  for (Taper taper : test::kAllTapers) {
    for (int trial = 0; trial < 50; ++trial) {
      const double xi = uxi(rng), eta = ue(rng), zeta = ue(rng);
      // X = o + R (l xi, a(xi) eta, b(xi) zeta).
      const Vec3 expected = o + R * Vec3(l * xi, sec.a(xi) * eta, sec.b(xi) * zeta);
      const Vec3 got = Map(e0, EvalShape(taper, l, sec, xi, eta, zeta));
      EXPECT_LT((got - expected).norm(), kPositionRoundoff) << ToString(taper) << " xi " << xi;
    }
  }
}

TEST(ShapeFunctions, PartitionOfUnityAndTranslation) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uxi(0.0, 1.0), ue(-0.5, 0.5);
  const Section sec = test::PaperSection();
  for (Taper taper : test::kAllTapers) {
    for (int trial = 0; trial < 20; ++trial) {
      const ShapeAt shape = EvalShape(taper, 1.0, sec, uxi(rng), ue(rng), ue(rng));
      // The position functions s1 and s5 sum to one: a rigid translation is exact.
      EXPECT_NEAR(shape.s(0) + shape.s(4), 1.0, 1e-15);
      EXPECT_NEAR(shape.ds(0, 0) + shape.ds(4, 0), 0.0, 1e-14);
    }
  }
}

TEST(ShapeFunctions, ParametricDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uxi(0.1, 0.9), ue(-0.4, 0.4);
  const Section sec = test::PaperSection();
  for (Taper taper : test::kAllTapers) {
    for (int trial = 0; trial < 10; ++trial) {
      const double p[3] = {uxi(rng), ue(rng), ue(rng)};
      const ShapeAt shape = EvalShape(taper, 1.3, sec, p[0], p[1], p[2]);
      for (int d = 0; d < 3; ++d) {
        double plus[3] = {p[0], p[1], p[2]}, minus[3] = {p[0], p[1], p[2]};
        plus[d] += kFdStep;
        minus[d] -= kFdStep;
        const Vec8 fd = (EvalShape(taper, 1.3, sec, plus[0], plus[1], plus[2]).s -
                         EvalShape(taper, 1.3, sec, minus[0], minus[1], minus[2]).s) /
                        (2 * kFdStep);
        EXPECT_LT((fd - shape.ds.col(d)).cwiseAbs().maxCoeff(), kFdTolerance) << ToString(taper) << " dir " << d;
      }
    }
  }
}

TEST(ShapeFunctions, PublishedModelIIDropsTheTaperTermOfTheAxialSlope) {
  const Section sec = test::PaperSection();
  const double l = 2.0, xi = 0.3, eta = 0.2, zeta = -0.1;
  const Mat83 d = PublishedModelIIGradients(l, sec, xi, eta, zeta);
  // ds3/dx = -a0 eta / l, ds7/dx = a1 eta / l, ds4/dx = -b0 zeta / l, ds8/dx = b1 zeta / l.
  EXPECT_DOUBLE_EQ(d(2, 0), -sec.a0 * eta / l);
  EXPECT_DOUBLE_EQ(d(6, 0), sec.a1 * eta / l);
  EXPECT_DOUBLE_EQ(d(3, 0), -sec.b0 * zeta / l);
  EXPECT_DOUBLE_EQ(d(7, 0), sec.b1 * zeta / l);
  // Transverse slopes as in model I; the position functions have no transverse slope.
  EXPECT_DOUBLE_EQ(d(2, 1), 1.0 - xi);
  EXPECT_DOUBLE_EQ(d(6, 1), xi);
  EXPECT_DOUBLE_EQ(d(3, 2), 1.0 - xi);
  EXPECT_DOUBLE_EQ(d(7, 2), xi);
  EXPECT_EQ(d(0, 1), 0.0);
  EXPECT_EQ(d(2, 2), 0.0);
  // Axial derivatives of the Hermite functions: (1/l) ds/dxi.
  EXPECT_DOUBLE_EQ(d(0, 0), (-6 * xi + 6 * xi * xi) / l);
}

}  // namespace
}  // namespace ancf
