// The dense-block LU: its blocks on a chain of nodes with joints, solutions against a dense LU
// (fresh values again, fill, a long run of equal columns split), and the failures that send a
// KKT system to KLU (a pivot only another block has, multiplier growth, scalar patterns).
#include "engine/linalg/block_lu.hpp"

#include <random>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "engine/base/isa.hpp"
#include "engine/linalg/kkt_system.hpp"

namespace ancf {
namespace {

// Relative residual bound of a solve of a well-conditioned system of order <= 100 [-].
constexpr double kSolveTolerance = 1e-12;

// A chain of kNodes nodes of `size` coordinates, each coupled to its neighbours (dense node
// blocks), with two joints: a 3-row one on the first 3 coordinates of node 0 and a 2-row one
// between nodes 2 and 4 (fill between them). Nodes of 12 coordinates take the kernels' fixed-size
// path where a node has one later node block, others the general one.
constexpr Index kNodes = 8, kNm = 5;

CscPattern ChainH(Index size) {
  std::vector<std::pair<Index, Index>> entries;
  for (Index a = 0; a < kNodes; ++a) {
    for (Index b = std::max<Index>(0, a - 1); b <= std::min<Index>(kNodes - 1, a + 1); ++b) {
      for (Index i = 0; i < size; ++i) {
        for (Index j = 0; j < size; ++j) entries.emplace_back(a * size + i, b * size + j);
      }
    }
  }
  return MakePattern(kNodes * size, kNodes * size, entries);
}

// far: the second joint's other node (4; 3 is node 2's neighbour: no fill inside H).
CscPattern ChainG(Index size, Index far = 4) {
  std::vector<std::pair<Index, Index>> entries;
  for (Index r = 0; r < 3; ++r) entries.emplace_back(r, r);
  for (Index r = 3; r < 5; ++r) {
    for (Index j = 0; j < 3; ++j) {
      entries.emplace_back(r, 2 * size + j);
      entries.emplace_back(r, far * size + j);
    }
  }
  return MakePattern(kNm, kNodes * size, entries);
}

// The chain's KKT values: H random with `diagonal` on its diagonal (diagonally dominant: 4 times
// the node size; 0: the node blocks need row swaps), G random (seeds seed and seed + 1).
std::vector<double> ChainValues(KktSystem& kkt, const CscPattern& hp, const CscPattern& gp, unsigned seed,
                                double diagonal);

// Random values in [-1, 1], with `diagonal` on the diagonal (diagonally dominant for large ones;
// the first joint's entries (r, r) are on it).
std::vector<double> RandomValues(const CscPattern& p, unsigned seed, double diagonal) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(static_cast<std::size_t>(p.nnz()));
  for (Index c = 0; c < p.cols; ++c) {
    for (Index k = p.colptr[c]; k < p.colptr[c + 1]; ++k) {
      x[static_cast<std::size_t>(k)] = p.rowind[static_cast<std::size_t>(k)] == c ? diagonal : u(rng);
    }
  }
  return x;
}

std::vector<double> ChainValues(KktSystem& kkt, const CscPattern& hp, const CscPattern& gp, unsigned seed,
                                double diagonal) {
  std::fill(kkt.values().begin(), kkt.values().end(), 0.0);
  kkt.AddToH(1.0, RandomValues(hp, seed, diagonal));
  kkt.AddConstraintJacobian(RandomValues(gp, seed + 1, 1.0));
  return {kkt.values().begin(), kkt.values().end()};
}

// H = hv in the system's values (assigned through its placed block, as SetTangent does).
void SetH(KktSystem& kkt, const CscPattern& hp, const std::vector<double>& hv) {
  const BlockValues h = kkt.H();
  for (Index c = 0; c < hp.cols; ++c) {
    for (Index k = hp.colptr[c]; k < hp.colptr[c + 1]; ++k) h.column(c)[k] = hv[static_cast<std::size_t>(k)];
  }
}

// Factorization of a copy of values (a block LU in place overwrites what it factorizes).
bool FactorCopy(BlockLu& lu, std::vector<double> values) { return lu.Factor(values); }

// || A x - b || / || b || after a factorization and solve, or -1 if the factorization failed.
double SolveResidual(BlockLu& lu, const CscPattern& p, const std::vector<double>& values) {
  std::vector<double> factors = values;
  if (!lu.Factor(factors)) return -1.0;
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(p.rows, -1.0, 2.0);
  Eigen::VectorXd x = b;
  lu.Solve(x);
  return (View(p, values) * x - b).norm() / b.norm();
}

// A 2 x 2 block matrix [[a I, I], [I, d I]] of blocks n x n, stored dense (two blocks for
// n = 48, the largest block).
CscPattern TwoBlocks(Index n) {
  std::vector<std::pair<Index, Index>> entries;
  for (Index i = 0; i < 2 * n; ++i) {
    for (Index j = 0; j < 2 * n; ++j) entries.emplace_back(i, j);
  }
  return MakePattern(2 * n, 2 * n, entries);
}

// The second block's rows multiplied by row_scale (rows in other units).
std::vector<double> TwoBlockValues(const CscPattern& p, Index n, double a, double d, double row_scale = 1.0) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  m.topLeftCorner(n, n).diagonal().setConstant(a);
  m.bottomRightCorner(n, n).diagonal().setConstant(d);
  m.topRightCorner(n, n).setIdentity();
  m.bottomLeftCorner(n, n).setIdentity();
  m.bottomRows(n) *= row_scale;
  std::vector<double> x;
  for (Index c = 0; c < p.cols; ++c) {
    for (Index k = p.colptr[c]; k < p.colptr[c + 1]; ++k) x.push_back(m(p.rowind[static_cast<std::size_t>(k)], c));
  }
  return x;
}

TEST(BlockLu, FindsTheNodeAndJointBlocksAndSolvesTheKktSystem) {
  for (Index size : {6, 12}) {
    const CscPattern hp = ChainH(size), gp = ChainG(size);
    KktSystem kkt(hp, gp);
    BlockLu lu(kkt.pattern(), kNm);
    // Node 0 is one block (its coordinate rows are the same; the joint rows do not split it), and
    // so is each joint's multipliers (they touch the same blocks).
    EXPECT_TRUE(lu.usable());
    EXPECT_EQ(lu.num_blocks(), kNodes + 2);
    // Sets of values on the same pattern, each factorized afresh: diagonally dominant, and with
    // a zero diagonal (row swaps inside every node block).
    for (unsigned seed : {1u, 3u}) {
      for (double diagonal : {4.0 * static_cast<double>(size), 0.0}) {
        const double r = SolveResidual(lu, kkt.pattern(), ChainValues(kkt, hp, gp, seed, diagonal));
        EXPECT_GE(r, 0.0) << "nodes of " << size << ", seed " << seed << ", diagonal " << diagonal;
        EXPECT_LT(r, kSolveTolerance) << "nodes of " << size << ", seed " << seed << ", diagonal " << diagonal;
      }
    }
  }
}

TEST(BlockLu, EveryInstructionSetAgreesWithTheBaseline) {
  // The copies differ by round-off only (FMA contractions, vector widths); each is repeatable.
  constexpr double kAcrossCopies = 1e-12;  // [-] relative, as the element kernel's copies
  const CscPattern hp = ChainH(12), gp = ChainG(12);
  KktSystem kkt(hp, gp);
  const std::vector<double> values = ChainValues(kkt, hp, gp, 5, 48.0);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(kkt.pattern().rows, -1.0, 2.0);
  const auto solve = [&](std::size_t copy) {
    BlockLu lu(kkt.pattern(), kNm, copy);
    std::vector<double> factors = values;
    EXPECT_TRUE(lu.Factor(factors));
    Eigen::VectorXd x = b;
    lu.Solve(x);
    return x;
  };
  const std::size_t baseline = isa::Built().size() - 1;
  const Eigen::VectorXd reference = solve(baseline);
  for (std::size_t i = 0; i < isa::Built().size(); ++i) {
    if (!isa::Runs(i)) continue;
    const Eigen::VectorXd x = solve(i);
    EXPECT_EQ(x, solve(i)) << isa::Built()[i];
    EXPECT_LE((x - reference).norm(), kAcrossCopies * reference.norm()) << isa::Built()[i];
  }
}

TEST(BlockLu, SplitsALongRunOfEqualColumnsAndFillsTheBlocks) {
  // A dense 100 x 100 matrix: one run of equal columns, split into blocks of at most 48 that the
  // factorization fills completely.
  std::vector<std::pair<Index, Index>> entries;
  for (Index i = 0; i < 100; ++i) {
    for (Index j = 0; j < 100; ++j) entries.emplace_back(i, j);
  }
  const CscPattern p = MakePattern(100, 100, entries);
  BlockLu lu(p, 0);
  EXPECT_EQ(lu.num_blocks(), 3);
  const double r = SolveResidual(lu, p, RandomValues(p, 5, 100.0));
  EXPECT_GE(r, 0.0);
  EXPECT_LT(r, kSolveTolerance);
}

TEST(BlockLu, FailsWhenAPivotIsInAnotherBlock) {
  // [[0, I], [I, 0]] is a permutation, but neither diagonal block can be factorized.
  const CscPattern p = TwoBlocks(48);
  BlockLu lu(p, 0);
  ASSERT_TRUE(lu.usable());
  EXPECT_FALSE(FactorCopy(lu, TwoBlockValues(p, 48, 0.0, 0.0)));
  // Near-singular diagonal blocks: multipliers of 1e10, past kMaxMultiplier, though the matrix
  // (eigenvalues about 1 and -1) is well conditioned.
  EXPECT_FALSE(FactorCopy(lu, TwoBlockValues(p, 48, 1e-10, 1e-10)));
  // The same with well-conditioned diagonal blocks: a solve to round-off.
  const double r = SolveResidual(lu, p, TwoBlockValues(p, 48, 2.0, 3.0));
  EXPECT_GE(r, 0.0);
  EXPECT_LT(r, kSolveTolerance);
}

TEST(BlockLu, BoundsTheMultipliersOfTheRowScaledMatrix) {
  // [[2 I, I], [1e12 I, 3e12 I]]: the second block's rows in other units. Its multipliers are
  // 5e11, but 1/3 on the row-scaled matrix, where the bound applies: accepted, and solved.
  // (The residual of such rows is round-off times 1e12: the solution is compared, against a
  // dense LU's.)
  const CscPattern p = TwoBlocks(48);
  BlockLu lu(p, 0);
  const std::vector<double> values = TwoBlockValues(p, 48, 2.0, 3.0, 1e12);
  std::vector<double> factors = values;
  ASSERT_TRUE(lu.Factor(factors));
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(p.rows, -1.0, 2.0);
  const Eigen::VectorXd expected = Eigen::MatrixXd(View(p, values)).partialPivLu().solve(b);
  Eigen::VectorXd x = b;
  lu.Solve(x);
  EXPECT_LT((x - expected).norm(), kSolveTolerance * expected.norm());
  // Near-singular diagonal blocks stay refused in any units.
  EXPECT_FALSE(FactorCopy(lu, TwoBlockValues(p, 48, 1e-10, 1e-10, 1e12)));
}

TEST(BlockLu, IsNotUsedOnScalarPatterns) {
  // A tridiagonal pattern has no equal consecutive columns: blocks of one, KLU's ground.
  std::vector<std::pair<Index, Index>> entries;
  for (Index i = 0; i < 10; ++i) {
    for (Index j = std::max<Index>(0, i - 1); j <= std::min<Index>(9, i + 1); ++j) entries.emplace_back(i, j);
  }
  const CscPattern p = MakePattern(10, 10, entries);
  BlockLu lu(p, 0);
  EXPECT_FALSE(lu.usable());
  EXPECT_FALSE(FactorCopy(lu, RandomValues(p, 6, 10.0)));
}

TEST(BlockLu, FactorizesInPlaceWhenThePatternHoldsEveryBlock) {
  // The chain's KKT pattern (the second joint between neighbours) lacks the joints' dense blocks
  // (G's structural zeros, the multipliers' diagonal blocks, their fill): the values are copied
  // into the blocks. With those entries added the same factorization works in the values, and
  // gives the same solution to round-off.
  const CscPattern hp = ChainH(12), gp = ChainG(12, 3);
  KktSystem kkt(hp, gp);
  BlockLu copied(kkt.pattern(), kNm);
  ASSERT_TRUE(copied.usable());
  EXPECT_FALSE(copied.in_place());
  ASSERT_FALSE(copied.missing().empty());
  for (const auto& [r, c] : copied.missing()) {
    EXPECT_EQ(kkt.pattern().Find(r, c), -1) << r << ", " << c;
    EXPECT_TRUE(r >= kNodes * 12 || c >= kNodes * 12) << "fill inside H at " << r << ", " << c;
  }
  const std::vector<double> values = ChainValues(kkt, hp, gp, 7, 48.0);
  std::vector<std::pair<Index, Index>> entries = copied.missing();
  for (Index c = 0; c < kkt.pattern().cols; ++c) {
    for (Index e = kkt.pattern().colptr[c]; e < kkt.pattern().colptr[c + 1]; ++e)
      entries.emplace_back(kkt.pattern().rowind[static_cast<std::size_t>(e)], c);
  }
  const CscPattern padded = MakePattern(kkt.pattern().rows, kkt.pattern().cols, entries);
  std::vector<double> padded_values(static_cast<std::size_t>(padded.nnz()), 0.0);
  for (Index c = 0; c < padded.cols; ++c) {
    for (Index e = kkt.pattern().colptr[c]; e < kkt.pattern().colptr[c + 1]; ++e)
      padded_values[static_cast<std::size_t>(padded.Find(kkt.pattern().rowind[static_cast<std::size_t>(e)], c))] =
          values[static_cast<std::size_t>(e)];
  }
  // The padded pattern's own analysis may order it otherwise (its joints touch more columns):
  // the analysed blocks are laid out on it.
  BlockLu in_place(kkt.pattern(), kNm);
  in_place.Relayout(padded);
  ASSERT_TRUE(in_place.in_place());
  EXPECT_FALSE(BlockLu(padded, kNm).in_place()) << "the padded pattern's own analysis";
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(padded.rows, -1.0, 2.0);
  std::vector<double> factors = values;
  ASSERT_TRUE(copied.Factor(factors));
  EXPECT_EQ(factors, values) << "the copying factorization left its input as it was";
  Eigen::VectorXd expected = b;
  copied.Solve(expected);
  std::vector<double> in_values = padded_values;
  ASSERT_TRUE(in_place.Factor(in_values));
  EXPECT_NE(in_values, padded_values) << "the factors are in the values";
  Eigen::VectorXd x = b;
  in_place.Solve(x);
  EXPECT_LT((x - expected).norm(), kSolveTolerance * expected.norm());
  EXPECT_LT((View(padded, padded_values) * x - b).norm(), kSolveTolerance * b.norm());
}

TEST(KktSystem, BlockFactorizationPadsThePatternAndFactorizesInPlace) {
  // Factorization::kBlocks adds the joints' blocks to the pattern as zeros (re-zeroed before each
  // factorization, whatever the factors left there) and factorizes in place; H and G are placed as
  // they were. With fill inside H (the second joint two nodes apart) it copies, as the pattern
  // cannot be padded without splitting H's columns.
  for (Index far : {3, 4}) {
    const CscPattern hp = ChainH(12), gp = ChainG(12, far);
    KktSystem plain(hp, gp);
    KktSystem kkt(hp, gp, RowScaling::kNone, Factorization::kBlocks);
    const bool in_place = far == 3;
    if (in_place) {
      EXPECT_GT(kkt.pattern().nnz(), plain.pattern().nnz());
    } else {
      EXPECT_EQ(kkt.pattern().nnz(), plain.pattern().nnz());
    }
    const std::vector<double> hv = RandomValues(hp, 11, 48.0), gv = RandomValues(gp, 12, 1.0);
    std::fill(plain.values().begin(), plain.values().end(), 0.0);
    plain.AddToH(1.0, hv);
    plain.AddConstraintJacobian(gv);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(kkt.pattern().rows, -1.0, 2.0);
    for (int round = 0; round < 2; ++round) {
      // Round 1 starts from the first round's factors: every value is assigned again.
      SetH(kkt, hp, hv);
      kkt.SetConstraintJacobian(gv);
      ASSERT_TRUE(kkt.Refactor());
      EXPECT_TRUE(kkt.blocks_used());
      EXPECT_EQ(kkt.values_consumed(), in_place);
      Eigen::VectorXd x = b;
      ASSERT_TRUE(kkt.Solve(x));
      EXPECT_LT((View(plain.pattern(), plain.values()) * x - b).norm(), kSolveTolerance * b.norm()) << round;
    }
  }
}

TEST(KktSystem, BlockFactorizationFallsBackToKluForGood) {
  // H = [[a I, I], [I, d I]] (no constraints) with tiny a and d: the block LU fails, KLU pivots
  // across the blocks. The pattern is dense, so the block LU works in place: its failure leaves
  // no matrix, which the caller assembles again for KLU.
  const CscPattern hp = TwoBlocks(48);
  const CscPattern gp = MakePattern(0, 96, {});
  KktSystem kkt(hp, gp, RowScaling::kNone, Factorization::kBlocks);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(96, -1.0, 2.0);
  const auto assemble = [&](double a, double d) {
    std::fill(kkt.values().begin(), kkt.values().end(), 0.0);
    kkt.AddToH(1.0, TwoBlockValues(hp, 48, a, d));
    return std::vector<double>(kkt.values().begin(), kkt.values().end());
  };
  const auto solve = [&](double a, double d) {
    const std::vector<double> matrix = assemble(a, d);
    if (!kkt.Refactor()) {
      EXPECT_TRUE(kkt.values_consumed());
      assemble(a, d);
      EXPECT_TRUE(kkt.Refactor());
    }
    Eigen::VectorXd x = b;
    EXPECT_TRUE(kkt.Solve(x));
    return (View(kkt.pattern(), matrix) * x - b).norm() / b.norm();
  };
  // Blocks while they succeed.
  EXPECT_LT(solve(2.0, 3.0), kSolveTolerance);
  EXPECT_TRUE(kkt.blocks_used());
  EXPECT_TRUE(kkt.values_consumed());
  // Near-singular diagonal blocks: refused by the multiplier bound after the inverses and the L
  // blocks are written, so Refactor is false with the values consumed; then KLU on the matrix
  // assembled again.
  const std::vector<double> matrix = assemble(1e-10, 1e-10);
  EXPECT_FALSE(kkt.Refactor());
  EXPECT_TRUE(kkt.values_consumed());
  EXPECT_NE(std::vector<double>(kkt.values().begin(), kkt.values().end()), matrix);
  EXPECT_LT(solve(1e-10, 1e-10), kSolveTolerance);
  EXPECT_FALSE(kkt.blocks_used());
  EXPECT_FALSE(kkt.values_consumed());
  // After the failure KLU stays, also for values the blocks could take.
  EXPECT_LT(solve(2.0, 3.0), kSolveTolerance);
  EXPECT_FALSE(kkt.blocks_used());
}

}  // namespace
}  // namespace ancf
