// CSC patterns and block placement.
#include "engine/linalg/pattern.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace ancf {
namespace {

TEST(CscPattern, SortsDeduplicatesAndFinds) {
  const CscPattern p = MakePattern(3, 4, {{2, 1}, {0, 1}, {2, 1}, {1, 3}, {0, 0}});
  EXPECT_EQ(p.nnz(), 4);
  EXPECT_EQ(p.colptr, (std::vector<Index>{0, 1, 3, 3, 4}));
  EXPECT_EQ(p.rowind, (std::vector<Index>{0, 0, 2, 1}));
  EXPECT_EQ(p.Find(2, 1), 2);
  EXPECT_EQ(p.Find(1, 1), -1);
  EXPECT_EQ(p.Find(1, 3), 3);
}

TEST(BlockSystem, PlacesBlocksAndTransposesAndScatters) {
  // [K G^T; G 0] with K 2x2 full and G 1x2.
  const CscPattern K = MakePattern(2, 2, {{0, 0}, {1, 0}, {0, 1}, {1, 1}});
  const CscPattern G = MakePattern(1, 2, {{0, 0}, {0, 1}});
  const BlockSystem sys(3, {{&K, 0, 0, false}, {&G, 2, 0, false}, {&G, 0, 2, true}});
  EXPECT_EQ(sys.pattern().nnz(), 8);
  std::vector<double> values(8, 0.0);
  const std::vector<double> k{1, 2, 3, 4}, g{5, 6};
  sys.Scatter(0, 1.0, k, values);
  sys.Scatter(1, 1.0, g, values);
  sys.Scatter(2, 2.0, g, values);
  const Eigen::MatrixXd A(View(sys.pattern(), values));
  Eigen::MatrixXd expected(3, 3);
  expected << 1, 3, 10, 2, 4, 12, 5, 6, 0;
  EXPECT_EQ(A, expected);
}

TEST(BlockSystem, ScatterEqualsDensePlacementOfOverlappingSparseBlocks) {
  // A banded 6 x 6 block with gaps, a 2 x 6 block below it and its transpose beside it, and a
  // second copy of the band over the first: runs must split at every gap and overlap.
  std::vector<std::pair<Index, Index>> band, rect;
  for (Index i = 0; i < 6; ++i) {
    for (Index j = std::max<Index>(0, i - 2); j <= std::min<Index>(5, i + 1); ++j) {
      if ((i + j) % 5 != 3) band.emplace_back(i, j);
    }
  }
  for (Index j = 0; j < 6; j += 2) rect.emplace_back(j % 2 == 0 ? 0 : 1, j);
  rect.emplace_back(1, 3);
  rect.emplace_back(1, 4);
  const CscPattern K = MakePattern(6, 6, band), G = MakePattern(2, 6, rect);
  const std::vector<BlockSystem::Placement> blocks{
      {&K, 0, 0, false}, {&G, 6, 0, false}, {&G, 0, 6, true}, {&K, 2, 1, false}};
  const BlockSystem sys(9, blocks);
  EXPECT_LT(sys.runs(0), static_cast<std::size_t>(K.nnz())) << "a column of consecutive rows is one run";
  std::vector<double> values(static_cast<std::size_t>(sys.pattern().nnz()), 0.0);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(9, 9);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const CscPattern& p = *blocks[b].pattern;
    std::vector<double> block(static_cast<std::size_t>(p.nnz()));
    const double w = 0.5 + static_cast<double>(b);
    for (Index c = 0; c < p.cols; ++c) {
      for (Index k = p.colptr[c]; k < p.colptr[c + 1]; ++k) {
        block[static_cast<std::size_t>(k)] = 1.0 + static_cast<double>(10 * b + static_cast<std::size_t>(k));
        const Index r = p.rowind[static_cast<std::size_t>(k)];
        const Index row = blocks[b].row_offset + (blocks[b].transposed ? c : r);
        const Index col = blocks[b].col_offset + (blocks[b].transposed ? r : c);
        expected(row, col) += w * block[static_cast<std::size_t>(k)];
      }
    }
    sys.Scatter(static_cast<int>(b), w, block, values);
  }
  EXPECT_EQ(Eigen::MatrixXd(View(sys.pattern(), values)), expected);
}

TEST(BlockSystem, PlacedViewAddsWhereScatterWould) {
  // [K G^T; G 0] with a banded K: every column of K and of G lands in consecutive slots.
  std::vector<std::pair<Index, Index>> band;
  for (Index i = 0; i < 5; ++i) {
    for (Index j = std::max<Index>(0, i - 1); j <= std::min<Index>(4, i + 1); ++j) band.emplace_back(i, j);
  }
  const CscPattern K = MakePattern(5, 5, band), G = MakePattern(1, 5, {{0, 0}, {0, 3}});
  const BlockSystem sys(6, {{&K, 0, 0, false}, {&G, 5, 0, false}, {&G, 0, 5, true}});
  std::vector<double> k(static_cast<std::size_t>(K.nnz()));
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = 1.0 + static_cast<double>(i);
  std::vector<double> scattered(static_cast<std::size_t>(sys.pattern().nnz()), 0.0), placed = scattered;
  sys.Scatter(0, 1.0, k, scattered);
  const BlockValues view = sys.Placed(0, placed);
  for (Index c = 0; c < K.cols; ++c) {
    for (Index e = K.colptr[c]; e < K.colptr[c + 1]; ++e) view.column(c)[e] += k[static_cast<std::size_t>(e)];
  }
  EXPECT_EQ(placed, scattered);
  // Assign overwrites the block's slots whatever they held.
  std::vector<double> assigned(scattered.size(), 99.0);
  sys.Assign(0, 1.0, k, assigned);
  for (std::size_t i = 0; i < assigned.size(); ++i) {
    if (scattered[i] != 0.0) {
      EXPECT_EQ(assigned[i], scattered[i]) << i;
    }
  }
  EXPECT_NO_THROW(sys.Placed(1, placed));
  // A transposed block, or a values array of the wrong size, has no such view.
  EXPECT_THROW(sys.Placed(2, placed), std::logic_error);
  std::vector<double> short_values(3);
  EXPECT_THROW(sys.Placed(0, short_values), std::logic_error);
  // A column with rows {0, 2} over one with row {1}: the entries of the first interleave.
  const CscPattern gapped = MakePattern(3, 1, {{0, 0}, {2, 0}}), middle = MakePattern(3, 1, {{1, 0}});
  const BlockSystem overlap(3, {{&gapped, 0, 0, false}, {&middle, 0, 0, false}});
  std::vector<double> values(static_cast<std::size_t>(overlap.pattern().nnz()));
  EXPECT_THROW(overlap.Placed(0, values), std::logic_error);
  EXPECT_NO_THROW(overlap.Placed(1, values));
}

}  // namespace
}  // namespace ancf
