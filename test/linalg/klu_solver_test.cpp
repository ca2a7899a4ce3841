// The KLU wrapper (with and without row scaling): solutions against a dense LU, refactorization
// with new values, fresh pivots when the kept ones degrade, singular matrices and size
// mismatches reported.
#include "engine/linalg/klu_solver.hpp"

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace ancf {
namespace {

// Relative residual bound of a sparse LU solve of a well-conditioned system of order 50 [-].
constexpr double kSolveTolerance = 1e-12;
// The same for the matrices without a usable diagonal, whose condition numbers reach about 1e3
// (a random banded matrix) [-].
constexpr double kDegradedSolveTolerance = 1e-10;

// A 50 x 50 banded pattern with a few far entries, every diagonal entry present.
CscPattern TestPattern() {
  std::vector<std::pair<Index, Index>> entries;
  for (Index i = 0; i < 50; ++i) {
    for (Index j = std::max<Index>(0, i - 3); j <= std::min<Index>(49, i + 3); ++j) entries.emplace_back(i, j);
  }
  entries.emplace_back(0, 49);
  entries.emplace_back(49, 0);
  entries.emplace_back(10, 40);
  return MakePattern(50, 50, entries);
}

// Diagonally dominant values (nonsingular), reproducibly random.
std::vector<double> Values(const CscPattern& p, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(static_cast<std::size_t>(p.nnz()));
  for (Index c = 0; c < p.cols; ++c) {
    for (Index k = p.colptr[c]; k < p.colptr[c + 1]; ++k)
      x[static_cast<std::size_t>(k)] = p.rowind[k] == c ? 20.0 : u(rng);
  }
  return x;
}

double RelativeResidual(const CscPattern& p, const std::vector<double>& values, const Eigen::VectorXd& x,
                        const Eigen::VectorXd& b) {
  return (View(p, values) * x - b).norm() / b.norm();
}

TEST(KluSolver, SolvesAndRefactorsWithNewValues) {
  const CscPattern p = TestPattern();
  for (const RowScaling scaling : {RowScaling::kMax, RowScaling::kNone}) {
    KluSolver klu(p, scaling);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(50, -1.0, 2.0);
    for (unsigned seed : {1u, 2u, 3u}) {
      const std::vector<double> values = Values(p, seed);
      ASSERT_TRUE(seed == 1u ? klu.Factor(values) : klu.Refactor(values));
      Eigen::VectorXd x = b;
      ASSERT_TRUE(klu.Solve(x));
      EXPECT_LT(RelativeResidual(p, values, x, b), kSolveTolerance) << "seed " << seed;
      // Against a dense LU of the same matrix.
      const Eigen::VectorXd dense = Eigen::MatrixXd(View(p, values)).partialPivLu().solve(b);
      EXPECT_LT((x - dense).norm(), kSolveTolerance * dense.norm());
    }
  }
}

// Values whose diagonal is negligible: the pivots of a diagonally dominant matrix no longer do.
std::vector<double> OffDiagonalValues(const CscPattern& p, unsigned seed) {
  std::vector<double> x = Values(p, seed);
  for (Index c = 0; c < p.cols; ++c) {
    for (Index k = p.colptr[c]; k < p.colptr[c + 1]; ++k) {
      if (p.rowind[k] == c) x[static_cast<std::size_t>(k)] = 1e-14;
    }
  }
  return x;
}

// A refactorization with the kept pivots would be inaccurate: the solver chooses fresh ones, and
// after alternating several times (the arena recycles the factorizations' memory) it still solves
// both kinds of matrix accurately.
TEST(KluSolver, ChoosesFreshPivotsWhenTheKeptOnesDegrade) {
  const CscPattern p = TestPattern();
  for (const RowScaling scaling : {RowScaling::kMax, RowScaling::kNone}) {
    KluSolver klu(p, scaling);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(50, -1.0, 2.0);
    ASSERT_TRUE(klu.Factor(Values(p, 5)));
    for (unsigned seed = 6; seed < 12; ++seed) {
      const std::vector<double> values = seed % 2 == 0 ? OffDiagonalValues(p, seed) : Values(p, seed);
      ASSERT_TRUE(klu.Refactor(values)) << "seed " << seed;
      Eigen::VectorXd x = b;
      ASSERT_TRUE(klu.Solve(x));
      const Eigen::VectorXd dense = Eigen::MatrixXd(View(p, values)).partialPivLu().solve(b);
      EXPECT_LT(RelativeResidual(p, values, x, b), kSolveTolerance) << "seed " << seed;
      EXPECT_LT((x - dense).norm(), kDegradedSolveTolerance * dense.norm()) << "seed " << seed;
    }
  }
}

TEST(KluSolver, ReportsSingularMatricesAndWrongSizes) {
  const CscPattern p = TestPattern();
  KluSolver klu(p);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(50);
  EXPECT_FALSE(klu.Solve(x)) << "no factorization yet";
  std::vector<double> values = Values(p, 4);
  EXPECT_FALSE(klu.Factor(std::vector<double>(values.begin(), values.end() - 1)));
  ASSERT_TRUE(klu.Factor(values));
  Eigen::VectorXd short_rhs = Eigen::VectorXd::Ones(49);
  EXPECT_FALSE(klu.Solve(short_rhs));
  // Column 7 zero: singular, for a fresh factorization and for a refactorization.
  for (Index k = p.colptr[7]; k < p.colptr[8]; ++k) values[static_cast<std::size_t>(k)] = 0.0;
  EXPECT_FALSE(klu.Refactor(values));
  EXPECT_FALSE(klu.Factor(values));
  EXPECT_FALSE(klu.Solve(x)) << "a failed factorization leaves nothing to solve with";
}

}  // namespace
}  // namespace ancf
