// KKT assembly (against a dense matrix built independently from the data and
// the cone scaling), expansion of large cones, factorisation and refinement.
#include <gtest/gtest.h>

#include <random>

#include "solver/conic/kkt_system.h"
#include "tests/solver/conic/random_problems.h"
#include "tests/solver/conic/test_support.h"

namespace vertiplan::conic {
namespace {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

struct Fixture {
  Problem pr;
  SparseMatrix Pup, Ahat;
  ConeSet cones;
  int p = 0;
};

Fixture Make(uint32_t seed, std::vector<int> soc, bool rank_deficient) {
  testing::RandomSpec spec;
  spec.n = 15;
  spec.p = 4;
  spec.nonnegative = 6;
  spec.soc = soc;
  spec.seed = seed;
  Fixture f;
  f.pr = testing::RandomFeasible(spec, rank_deficient).problem;
  f.Pup = f.pr.P;
  f.p = static_cast<int>(f.pr.A.rows());
  Mat Ad(f.p + f.pr.G.rows(), spec.n);
  Ad << Mat(f.pr.A), Mat(f.pr.G);
  f.Ahat = Ad.sparseView(1e-300, 1.0);
  f.cones.Init(f.pr.cones);
  return f;
}

Vec Interior(const Cones& c, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.1, 2.0);
  std::normal_distribution<double> g(0.0, 1.0);
  Vec x(c.rows());
  for (int i = 0; i < c.nonnegative; ++i) x[i] = u(rng);
  int off = c.nonnegative;
  for (int k : c.soc) {
    for (int i = 1; i < k; ++i) x[off + i] = g(rng);
    x[off] = x.segment(off + 1, k - 1).norm() + u(rng);
    off += k;
  }
  return x;
}

// Reduced (n + p + m) KKT matrix, unregularised, built from definitions.
Mat DenseReducedKkt(const Fixture& f, const ConeSet& cs) {
  const int n = f.pr.num_variables(), nc = static_cast<int>(f.Ahat.rows());
  Mat K = Mat::Zero(n + nc, n + nc);
  K.topLeftCorner(n, n) = Mat(testing::SymmetricP(f.pr));
  K.block(0, n, n, nc) = Mat(f.Ahat).transpose();
  K.block(n, 0, nc, n) = Mat(f.Ahat);
  const int m = cs.rows();
  K.bottomRightCorner(m, m) = testing::DenseMinusWtW(cs);
  return K;
}

class KktTest : public ::testing::TestWithParam<std::string> {};

TEST_P(KktTest, AssemblyMatchesDefinitionAndSolvesAccurately) {
  std::mt19937 rng(99);
  // Cones of size 3 and 4 stay dense; 6 and 9 are expanded.
  Fixture f = Make(4, {3, 6, 4, 9}, false);
  const Vec s = Interior(f.pr.cones, rng), z = Interior(f.pr.cones, rng);
  ASSERT_TRUE(f.cones.UpdateScaling(s.data(), z.data()));
  KktSystem kkt;
  KktSystem::Options opt;
  opt.backend = GetParam();
  opt.expansion_min_dim = 5;
  ASSERT_EQ(kkt.Setup(f.Pup, f.Ahat, f.p, f.cones, opt), "");
  ASSERT_TRUE(kkt.FillCones(f.cones));
  ASSERT_TRUE(kkt.Factor());
  const int n = f.pr.num_variables(), nc = static_cast<int>(f.Ahat.rows());
  EXPECT_EQ(kkt.dim(), n + nc + 2 * 2);
  // The stored matrix, with the two extra rows per expanded cone eliminated
  // (Schur complement) and the static regularisation removed, is the reduced
  // KKT matrix.
  Mat Kfull = Mat(kkt.Matrix());
  Kfull = Kfull.selfadjointView<Eigen::Upper>();
  const int N = kkt.dim(), r = N - (n + nc);
  for (int i = 0; i < n; ++i) Kfull(i, i) -= opt.static_reg;
  for (int i = n; i < N; ++i) Kfull(i, i) += opt.static_reg;
  for (int e = 0; e < 2; ++e)
    Kfull(n + nc + 2 * e + 1, n + nc + 2 * e + 1) -= 2 * opt.static_reg;
  const Mat K11 = Kfull.topLeftCorner(n + nc, n + nc);
  const Mat K12 = Kfull.topRightCorner(n + nc, r);
  const Mat K22 = Kfull.bottomRightCorner(r, r);
  const Mat Schur = K11 - K12 * K22.inverse() * K12.transpose();
  const Mat Kref = DenseReducedKkt(f, f.cones);
  EXPECT_LT((Schur - Kref).lpNorm<Eigen::Infinity>(),
            1e-8 * Kref.lpNorm<Eigen::Infinity>());
  // Solve with refinement against the unregularised matrix.
  std::normal_distribution<double> g(0.0, 1.0);
  const Vec rhs = Vec::NullaryExpr(n + nc, [&]() { return g(rng); });
  Vec x(n), zz(nc);
  const double res = kkt.Solve(rhs.data(), rhs.data() + n, x.data(), zz.data());
  Vec sol(n + nc);
  sol << x, zz;
  const Vec ref = Kref.fullPivLu().solve(rhs);
  EXPECT_LT((Kref * sol - rhs).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LT((sol - ref).lpNorm<Eigen::Infinity>(), 1e-7 * (1 + ref.norm()));
  EXPECT_LT(res, 1e-9);
  EXPECT_GT(kkt.factor_nnz(), 0);
}

TEST_P(KktTest, RankDeficientEqualitiesAreRegularised) {
  // Duplicated equality rows: the unregularised matrix is singular; the
  // factorisation must still succeed and a consistent system be solved.
  Fixture f = Make(8, {3, 4}, true);
  std::mt19937 rng(1);
  const Vec s = Interior(f.pr.cones, rng), z = Interior(f.pr.cones, rng);
  ASSERT_TRUE(f.cones.UpdateScaling(s.data(), z.data()));
  KktSystem kkt;
  KktSystem::Options opt;
  opt.backend = GetParam();
  ASSERT_EQ(kkt.Setup(f.Pup, f.Ahat, f.p, f.cones, opt), "");
  ASSERT_TRUE(kkt.FillCones(f.cones));
  ASSERT_TRUE(kkt.Factor());
  const Mat Kref = DenseReducedKkt(f, f.cones);
  const int N = static_cast<int>(Kref.rows());
  std::normal_distribution<double> g(0.0, 1.0);
  const Vec xtrue = Vec::NullaryExpr(N, [&]() { return g(rng); });
  const Vec rhs = Kref * xtrue;  // consistent right-hand side
  const int n = f.pr.num_variables();
  Vec x(n), zz(N - n);
  kkt.Solve(rhs.data(), rhs.data() + n, x.data(), zz.data());
  Vec sol(N);
  sol << x, zz;
  EXPECT_LT((Kref * sol - rhs).lpNorm<Eigen::Infinity>(),
            1e-6 * (1 + rhs.lpNorm<Eigen::Infinity>()));
  // x is unique (the duplicated rows only make y non-unique).
  EXPECT_LT((x - xtrue.head(n)).lpNorm<Eigen::Infinity>(), 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Backends, KktTest, ::testing::Values("ldl", "eigen"));

}  // namespace
}  // namespace vertiplan::conic
