// SparseLdl's supernode count on patterns whose factor is known by hand.
#include <gtest/gtest.h>

#include <vector>

#include "solver/conic/sparse_ldl.h"

namespace vertiplan::conic {
namespace {

// Upper-triangle CSC of a pattern given by its upper entries per column
// (rows sorted, the diagonal last).
struct Pattern {
  std::vector<int> ap{0}, ai;
  void Column(std::vector<int> rows_above, int j) {
    for (int r : rows_above) ai.push_back(r);
    ai.push_back(j);
    ap.push_back(static_cast<int>(ai.size()));
  }
};

TEST(SparseLdl, SupernodesOfDiagonalTridiagonalAndDenseFactors) {
  const int n = 6;
  Pattern diag, tri, dense;
  for (int j = 0; j < n; ++j) {
    diag.Column({}, j);
    tri.Column(j > 0 ? std::vector<int>{j - 1} : std::vector<int>{}, j);
    std::vector<int> above;
    for (int i = 0; i < j; ++i) above.push_back(i);
    dense.Column(above, j);
  }
  SparseLdl ldl;
  ASSERT_TRUE(ldl.Analyze(n, diag.ap.data(), diag.ai.data()));
  EXPECT_EQ(ldl.supernodes(), n);  // no column has a child
  ASSERT_TRUE(ldl.Analyze(n, tri.ap.data(), tri.ai.data()));
  // Columns of one entry each, the last of none: only the last two merge.
  EXPECT_EQ(ldl.factor_nnz(), n - 1);
  EXPECT_EQ(ldl.supernodes(), n - 1);
  ASSERT_TRUE(ldl.Analyze(n, dense.ap.data(), dense.ai.data()));
  EXPECT_EQ(ldl.factor_nnz(), n * (n - 1) / 2);
  EXPECT_EQ(ldl.supernodes(), 1);  // one dense block
}

}  // namespace
}  // namespace vertiplan::conic
