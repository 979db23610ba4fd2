// Elimination of single-entry orthant rows (variable bounds) and
// condensation of constant-t SOCs from the KKT matrix: the reduced solve must
// reproduce the full KKT solve, and both must solve the unregularised system
// built densely from the definitions.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "solver/conic/kkt_system.h"
#include "tests/solver/conic/test_support.h"

namespace vertiplan::conic {
namespace {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

struct Data {
  SparseMatrix Pup, Ahat;
  Cones cones;
  int p = 0, n = 0, bounds = 0;
  int condensable_rows = 0;  // rows of the constant-t SOCs
  Mat Pfull, Afull;
};

// n variables, p dense equality rows, `general` dense orthant rows, then
// `bounds` single-entry orthant rows (some columns bounded twice, signs and
// magnitudes mixed), then SOCs of the given dimensions (dense rows but every
// third entry), then the `constant_t` SOCs: an empty t-row and one entry per
// u-row in distinct columns (every fourth u-row empty; consecutive cones
// share columns, and the columns are bounded too). `diagonal_p`: P diagonal,
// so the condensed column pairs are new entries of the pattern.
Data MakeData(int n, int p, int general, int bounds, std::vector<int> soc,
              uint32_t seed, std::vector<int> constant_t = {},
              bool diagonal_p = false) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_int_distribution<int> col(0, n - 1);
  Data d;
  d.n = n;
  d.p = p;
  d.bounds = bounds;
  d.cones.nonnegative = general + bounds;
  d.cones.soc = soc;
  for (int k : constant_t) d.cones.soc.push_back(k);
  const int m = d.cones.rows();
  const Mat B = Mat::NullaryExpr(n, n, [&]() { return g(rng); });
  d.Pfull = 0.1 * B.transpose() * B;
  if (diagonal_p) d.Pfull = Mat(d.Pfull.diagonal().asDiagonal());
  d.Afull = Mat::Zero(p + m, n);
  for (int r = 0; r < p + general; ++r) {
    for (int j = 0; j < n; ++j) d.Afull(r, j) = g(rng);
  }
  for (int b = 0; b < bounds; ++b) {
    const int j = b < n ? b : col(rng);
    const double v = (b % 2 ? -1.0 : 1.0) * (b % 3 == 2 ? 2.5 * (1 + b) : 1.0);
    d.Afull(p + general + b, j) = v;
  }
  int r = p + general + bounds;
  for (int k : soc) {
    for (int e = r + k; r < e; ++r) {
      for (int j = 0; j < n; ++j) {
        if ((r + j) % 3 != 0) d.Afull(r, j) = g(rng);
      }
    }
  }
  int start_col = 0;
  for (int k : constant_t) {
    for (int i = 1; i < k; ++i) {
      if (i % 4 != 3) d.Afull(r + i, (start_col + i - 1) % n) = g(rng);
    }
    d.condensable_rows += k;
    start_col += k / 2;
    r += k;
  }
  d.Pup = Mat(d.Pfull.triangularView<Eigen::Upper>()).sparseView(1e-300, 1.0);
  d.Ahat = d.Afull.sparseView(1e-300, 1.0);
  d.Pup.makeCompressed();
  d.Ahat.makeCompressed();
  return d;
}

// Interior s, z with orthant ratios s/z = H spread over [10^-decades,
// 10^decades] (the NT scaling of active and inactive bounds); SOC points
// t = ||u|| + gap with gap in [0.1, 2), or gap * ||u|| with gap =
// soc_relative_gap when that is positive (near the boundary).
void Scale(const Data& d, double decades, uint32_t seed, ConeSet* cs,
           double soc_relative_gap = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.1, 2.0), e(-decades, decades);
  std::normal_distribution<double> g(0.0, 1.0);
  const int m = d.cones.rows();
  Vec s(m), z(m);
  for (int i = 0; i < d.cones.nonnegative; ++i) {
    const double h = std::pow(10.0, e(rng));
    z[i] = u(rng) / std::sqrt(h);
    s[i] = h * z[i];
  }
  int off = d.cones.nonnegative;
  for (int k : d.cones.soc) {
    for (Vec* v : {&s, &z}) {
      for (int i = 1; i < k; ++i) (*v)[off + i] = g(rng);
      const double nu = v->segment(off + 1, k - 1).norm();
      (*v)[off] =
          soc_relative_gap > 0.0 ? nu * (1.0 + soc_relative_gap) : nu + u(rng);
    }
    off += k;
  }
  cs->Init(d.cones);
  ASSERT_TRUE(cs->UpdateScaling(s.data(), z.data()));
}

// The unregularised KKT matrix [P A'; A -W'W] from the definitions.
Mat DenseKkt(const Data& d, const ConeSet& cs) {
  const int n = d.n, nc = static_cast<int>(d.Afull.rows()), m = cs.rows();
  Mat K = Mat::Zero(n + nc, n + nc);
  K.topLeftCorner(n, n) = d.Pfull;
  K.block(0, n, n, nc) = d.Afull.transpose();
  K.block(n, 0, nc, n) = d.Afull;
  K.bottomRightCorner(m, m) = testing::DenseMinusWtW(cs);
  return K;
}

struct Solved {
  Vec sol;
  double residual = 0;
  int dim = 0, eliminated = 0;
  double refinements = 0;
};

Solved SolveWith(const Data& d, const ConeSet& cs, bool eliminate,
                 const std::string& backend, const Vec& rhs,
                 bool condense = false) {
  KktSystem kkt;
  KktSystem::Options opt;
  opt.backend = backend;
  opt.eliminate_bounds = eliminate;
  opt.condense_socs = condense;
  Solved out;
  EXPECT_EQ(kkt.Setup(d.Pup, d.Ahat, d.p, cs, opt), "");
  EXPECT_TRUE(kkt.FillCones(cs));
  EXPECT_TRUE(kkt.Factor());
  const int n = d.n, nc = static_cast<int>(d.Ahat.rows());
  Vec x(n), z(nc);
  out.residual = kkt.Solve(rhs.data(), rhs.data() + n, x.data(), z.data());
  out.sol.resize(n + nc);
  out.sol << x, z;
  out.dim = kkt.dim();
  out.eliminated = kkt.eliminated_rows();
  out.refinements = kkt.Refinements();
  return out;
}

class KktBoundsTest : public ::testing::TestWithParam<std::string> {};

void CheckAgainstFull(const Data& d, double decades, double tol_rel,
                      const std::string& backend, bool condense = false,
                      double soc_relative_gap = 0.0) {
  ConeSet cs;
  Scale(d, decades, 7, &cs, soc_relative_gap);
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const int N = d.n + static_cast<int>(d.Ahat.rows());
  const Vec rhs = Vec::NullaryExpr(N, [&]() { return g(rng); });
  const Solved red = SolveWith(d, cs, true, backend, rhs, condense);
  const Solved full = SolveWith(d, cs, false, backend, rhs);
  const int removed = d.bounds + (condense ? d.condensable_rows : 0);
  EXPECT_EQ(red.eliminated, removed);
  EXPECT_EQ(full.eliminated, 0);
  // (A condensed SOC takes its two expansion rows along.)
  EXPECT_GE(full.dim - red.dim, removed);
  // The reduced solve equals the full KKT solve.
  EXPECT_LT((red.sol - full.sol).lpNorm<Eigen::Infinity>(),
            tol_rel * full.sol.lpNorm<Eigen::Infinity>());
  // Both solve the unregularised system (independent dense check), and the
  // residual the reduced solve reports is that of the full system.
  const Mat K = DenseKkt(d, cs);
  const double rn = rhs.lpNorm<Eigen::Infinity>();
  const double scale =
      K.lpNorm<Eigen::Infinity>() * full.sol.lpNorm<Eigen::Infinity>();
  const double true_red = (K * red.sol - rhs).lpNorm<Eigen::Infinity>();
  const double true_full = (K * full.sol - rhs).lpNorm<Eigen::Infinity>();
  EXPECT_LT(true_red, 1e-12 * (rn + scale));
  EXPECT_LT(red.residual, 1e-12 * (rn + scale));
  EXPECT_NEAR(red.residual, true_red, 1e-14 * (rn + scale));
  // Not worse than without elimination (to roundoff), and the reduced
  // factorisation is the full one's Schur complement, not an approximation
  // the refinement has to make up for.
  EXPECT_LT(true_red, 10.0 * true_full + 1e-15 * (rn + scale));
  EXPECT_LE(red.refinements, full.refinements);
}

TEST_P(KktBoundsTest, MixedRowsReducedSolveEqualsFullSolve) {
  // Equalities, general orthant rows, bounds (two columns bounded twice) and
  // SOCs of dimension 3 (dense) and 6 (expanded).
  const Data d = MakeData(12, 3, 5, 14, {3, 6}, 11);
  CheckAgainstFull(d, 4.0, 1e-10, GetParam());
}

TEST_P(KktBoundsTest, OnlyBoundRows) {
  // A box-constrained QP with equalities: every cone row is a bound.
  const Data d = MakeData(10, 2, 0, 20, {}, 12);
  CheckAgainstFull(d, 4.0, 1e-10, GetParam());
}

TEST_P(KktBoundsTest, ExtremeScalingAtActiveAndInactiveBounds) {
  // W^2 from 1e-12 to 1e12: g^2 / (W^2 + eps) reaches 1e8 on the diagonal.
  // The system itself is then ill-conditioned, so the two solves agree only
  // to the accuracy the conditioning allows; the residuals must stay tiny.
  const Data d = MakeData(12, 3, 5, 14, {4}, 13);
  CheckAgainstFull(d, 12.0, 1e-6, GetParam());
}

TEST_P(KktBoundsTest, ConstantTSocsCondensed) {
  // Constant-t SOCs of dimension 3, 4 and 6 (dense P: their column pairs
  // are entries already), next to a general SOC and bounds on the same
  // columns.
  const Data d = MakeData(12, 3, 5, 14, {4}, 31, {3, 4, 6, 5});
  ASSERT_EQ(d.condensable_rows, 18);
  CheckAgainstFull(d, 4.0, 1e-10, GetParam(), true);
}

TEST_P(KktBoundsTest, ConstantTSocsCondensedIntoADiagonalP) {
  // P diagonal: the condensed pairs are new entries of the pattern.
  const Data d = MakeData(14, 4, 0, 6, {}, 32, {4, 4, 4, 7}, true);
  CheckAgainstFull(d, 3.0, 1e-10, GetParam(), true);
}

TEST_P(KktBoundsTest, ConstantTSocsNearTheBoundary) {
  // s and z 1e-8 (relative) from the SOC boundary, orthant ratios over 16
  // decades: the condensed blocks eta^-2 (I + 2 w_u w_u') are far from
  // the identity and the system is ill-conditioned.
  const Data d = MakeData(12, 3, 2, 6, {}, 33, {4, 5, 4});
  CheckAgainstFull(d, 8.0, 1e-6, GetParam(), true, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(Backends, KktBoundsTest,
                         ::testing::Values("ldl", "eigen"));

TEST(KktBounds, ValueUpdatesReachTheEliminatedRows) {
  // New values of the bound entries (same pattern) must enter the reduced
  // matrix and the recovery of z.
  Data d = MakeData(8, 1, 2, 10, {3}, 21);
  ConeSet cs;
  Scale(d, 2.0, 5, &cs);
  KktSystem kkt;
  KktSystem::Options opt;
  opt.eliminate_bounds = true;
  ASSERT_EQ(kkt.Setup(d.Pup, d.Ahat, d.p, cs, opt), "");
  for (int r = d.p + 2; r < d.p + 12; ++r) d.Afull.row(r) *= 3.0;
  d.Ahat = d.Afull.sparseView(1e-300, 1.0);
  d.Ahat.makeCompressed();
  kkt.FillData(d.Pup, d.Ahat);
  ASSERT_TRUE(kkt.FillCones(cs));
  ASSERT_TRUE(kkt.Factor());
  const int N = d.n + static_cast<int>(d.Ahat.rows());
  const Vec rhs = Vec::LinSpaced(N, -1.0, 2.0);
  Vec x(d.n), z(N - d.n);
  const double res =
      kkt.Solve(rhs.data(), rhs.data() + d.n, x.data(), z.data());
  Vec sol(N);
  sol << x, z;
  const Mat K = DenseKkt(d, cs);
  EXPECT_EQ(kkt.eliminated_rows(), 10);
  EXPECT_LT((K * sol - rhs).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_LT(res, 1e-10);
}

}  // namespace
}  // namespace vertiplan::conic
