// CSC patterns and block placement.
#include "engine/assembly/pattern.hpp"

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

}  // namespace
}  // namespace ancf
