// The KKT system: its layout against a dense [H G^T; G 0], solutions against a dense LU, the
// scaled Newton increment against the unscaled system, and refactorization with new values.
#include "engine/linalg/kkt_system.hpp"

#include <limits>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace ancf {
namespace {

// Relative residual bound of a solve of a well-conditioned system of order 14 [-].
constexpr double kSolveTolerance = 1e-12;

constexpr Index kN = 10, kM = 4;

// H: tridiagonal 10 x 10; G: 4 x 10 with two entries a row.
CscPattern HPattern() {
  std::vector<std::pair<Index, Index>> entries;
  for (Index i = 0; i < kN; ++i) {
    for (Index j = std::max<Index>(0, i - 1); j <= std::min<Index>(kN - 1, i + 1); ++j) entries.emplace_back(i, j);
  }
  return MakePattern(kN, kN, entries);
}

CscPattern GPattern() {
  std::vector<std::pair<Index, Index>> entries;
  for (Index r = 0; r < kM; ++r) {
    entries.emplace_back(r, 2 * r);
    entries.emplace_back(r, 2 * r + 3);
  }
  return MakePattern(kM, kN, entries);
}

std::vector<double> RandomValues(const CscPattern& p, unsigned seed, double diagonal) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(static_cast<std::size_t>(p.nnz()));
  for (Index c = 0; c < p.cols; ++c) {
    for (Index k = p.colptr[c]; k < p.colptr[c + 1]; ++k)
      x[static_cast<std::size_t>(k)] = p.rowind[k] == c ? diagonal : u(rng);
  }
  return x;
}

// The dense [H G^T; G 0].
Eigen::MatrixXd Dense(const CscPattern& hp, const std::vector<double>& h, const CscPattern& gp,
                      const std::vector<double>& g) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(kN + kM, kN + kM);
  A.topLeftCorner(kN, kN) = Eigen::MatrixXd(View(hp, h));
  A.bottomLeftCorner(kM, kN) = Eigen::MatrixXd(View(gp, g));
  A.topRightCorner(kN, kM) = A.bottomLeftCorner(kM, kN).transpose();
  return A;
}

TEST(KktSystem, LaysOutHAndGAndSolves) {
  const CscPattern hp = HPattern(), gp = GPattern();
  KktSystem kkt(hp, gp);
  EXPECT_EQ(kkt.num_q(), kN);
  EXPECT_EQ(kkt.num_lambda(), kM);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(kN + kM, -1.0, 2.0);
  for (unsigned seed : {1u, 2u}) {
    const std::vector<double> h = RandomValues(hp, seed, 10.0), g = RandomValues(gp, seed + 10, 0.0);
    std::fill(kkt.values().begin(), kkt.values().end(), 0.0);
    kkt.AddToH(1.0, h);
    kkt.AddConstraintJacobian(g);
    const Eigen::MatrixXd A = Dense(hp, h, gp, g);
    EXPECT_EQ((Eigen::MatrixXd(View(kkt.pattern(), kkt.values())) - A).cwiseAbs().maxCoeff(), 0.0);
    ASSERT_TRUE(seed == 1u ? kkt.Factor() : kkt.Refactor());
    Eigen::VectorXd x = b;
    ASSERT_TRUE(kkt.Solve(x));
    EXPECT_LT((A * x - b).norm(), kSolveTolerance * b.norm()) << "seed " << seed;
  }
}

TEST(KktSystem, SetConstraintJacobianAssignsTheGBlocks) {
  // Over stale values (NaN): H assigned through its block, G and G^T by SetConstraintJacobian,
  // the whole matrix written.
  const CscPattern hp = HPattern(), gp = GPattern();
  KktSystem kkt(hp, gp);
  const std::vector<double> h = RandomValues(hp, 3, 10.0), g = RandomValues(gp, 13, 0.0);
  std::fill(kkt.values().begin(), kkt.values().end(), std::numeric_limits<double>::quiet_NaN());
  const BlockValues placed = kkt.H();
  for (Index c = 0; c < hp.cols; ++c) {
    for (Index k = hp.colptr[c]; k < hp.colptr[c + 1]; ++k) placed.column(c)[k] = h[static_cast<std::size_t>(k)];
  }
  kkt.SetConstraintJacobian(g);
  // Elementwise (a NaN left anywhere compares unequal; maxCoeff would skip it).
  EXPECT_TRUE((Eigen::MatrixXd(View(kkt.pattern(), kkt.values())).array() == Dense(hp, h, gp, g).array()).all());
}

TEST(KktSystem, AddsStraightIntoTheHBlockOfAnyValues) {
  const CscPattern hp = HPattern(), gp = GPattern();
  const KktSystem kkt(hp, gp);
  const std::vector<double> h = RandomValues(hp, 3, 5.0);
  std::vector<double> values(static_cast<std::size_t>(kkt.pattern().nnz()), 0.0);
  // Through the block view, as an assembly adds its tangent, and by AddToH: the same values.
  const BlockValues block = kkt.H(values);
  for (Index c = 0; c < hp.cols; ++c) {
    for (Index k = hp.colptr[c]; k < hp.colptr[c + 1]; ++k) block.column(c)[k] += 2.0 * h[static_cast<std::size_t>(k)];
  }
  std::vector<double> expected(values.size(), 0.0);
  kkt.AddToH(2.0, h, expected);
  EXPECT_EQ(values, expected);
}

TEST(KktSystem, ScaledNewtonIncrementSolvesTheUnscaledSystem) {
  // An iteration matrix H = S / s of O(1/s), as generalized-alpha's (mass over beta h^2): the
  // factorized [s H, G^T; G, 0] is O(1), and SolveScaled(s, r) must give the solution of the
  // unscaled [H, G^T; G, 0] [dq; dlambda] = -r.
  const CscPattern hp = HPattern(), gp = GPattern();
  KktSystem kkt(hp, gp);
  constexpr double s = 2.5e-7;  // beta h^2 of a 1e-3 s step [s^2]
  std::vector<double> h = RandomValues(hp, 4, 10.0);
  for (double& x : h) x /= s;
  const std::vector<double> g = RandomValues(gp, 5, 0.0);
  kkt.AddToH(s, h);
  kkt.AddConstraintJacobian(g);
  ASSERT_TRUE(kkt.Factor());
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(kN + kM, 0.5, -1.5);
  Eigen::VectorXd dx(kN + kM);
  ASSERT_TRUE(kkt.SolveScaled(s, r, dx));
  // Against the residual of the unscaled system, row block by row block (their units differ).
  const Eigen::VectorXd residual = Dense(hp, h, gp, g) * dx + r;
  EXPECT_LT(residual.head(kN).norm(), kSolveTolerance * (r.head(kN).norm() + (View(hp, h) * dx.head(kN)).norm()));
  EXPECT_LT(residual.tail(kM).norm(), kSolveTolerance * r.tail(kM).norm());
}

TEST(KktSystem, SolveWithoutFactorizationFails) {
  const CscPattern hp = HPattern(), gp = GPattern();
  const KktSystem kkt(hp, gp);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(kN + kM);
  EXPECT_FALSE(kkt.Solve(x));
}

}  // namespace
}  // namespace ancf
