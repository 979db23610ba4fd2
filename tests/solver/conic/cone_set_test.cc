// Cone kernels: NT scaling point, Jordan algebra, step to the boundary,
// expansion of large SOC blocks, shift into the interior.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solver/conic/cone_set.h"

namespace vertiplan::conic {
namespace {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

Cones TestCones() {
  Cones c;
  c.nonnegative = 3;
  c.soc = {1, 2, 3, 4, 7};
  return c;
}

Vec RandomInterior(const Cones& cones, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.05, 3.0);
  Vec x(cones.rows());
  for (int i = 0; i < cones.nonnegative; ++i) x[i] = u(rng);
  int off = cones.nonnegative;
  for (int k : cones.soc) {
    for (int i = 1; i < k; ++i) x[off + i] = 2.0 * g(rng);
    x[off] = x.segment(off + 1, k - 1).norm() + u(rng);
    off += k;
  }
  return x;
}

// Dense W from its action on unit vectors.
Mat DenseW(const ConeSet& cs, bool inverse) {
  const int m = cs.rows();
  Mat W(m, m);
  Vec e = Vec::Zero(m), y(m);
  for (int j = 0; j < m; ++j) {
    e.setZero();
    e[j] = 1.0;
    if (inverse) {
      cs.MulWinv(e.data(), y.data());
    } else {
      cs.MulW(e.data(), y.data());
    }
    W.col(j) = y;
  }
  return W;
}

TEST(ConeSet, NesterovToddScalingPoint) {
  std::mt19937 rng(7);
  ConeSet cs;
  cs.Init(TestCones());
  for (int trial = 0; trial < 20; ++trial) {
    const Vec s = RandomInterior(TestCones(), rng);
    const Vec z = RandomInterior(TestCones(), rng);
    ASSERT_TRUE(cs.UpdateScaling(s.data(), z.data()));
    const int m = cs.rows();
    Vec wz(m), wis(m);
    cs.MulW(z.data(), wz.data());
    cs.MulWinv(s.data(), wis.data());
    const Vec lam = Eigen::Map<const Vec>(cs.lambda(), m);
    // lambda = W z = W^-1 s, computed three different ways.
    EXPECT_LT((wz - lam).lpNorm<Eigen::Infinity>(), 1e-10 * (1 + lam.norm()));
    EXPECT_LT((wis - lam).lpNorm<Eigen::Infinity>(), 1e-10 * (1 + lam.norm()));
    const Mat W = DenseW(cs, false), Wi = DenseW(cs, true);
    EXPECT_LT((W * Wi - Mat::Identity(m, m)).lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_LT((W - W.transpose()).lpNorm<Eigen::Infinity>(), 1e-12 * W.norm());
    // W'W = H blockwise, and H maps z to s (the defining NT property).
    const Mat H = W.transpose() * W;
    EXPECT_LT((H * z - s).lpNorm<Eigen::Infinity>(), 1e-9 * (1 + s.norm()));
    for (int c = 0; c < cs.num_soc(); ++c) {
      const int off = cs.soc_offset(c), k = cs.soc_dim(c);
      for (int r = 0; r < k; ++r) {
        for (int col = 0; col < k; ++col) {
          EXPECT_NEAR(cs.SocH(c, r, col), H(off + r, off + col),
                      1e-9 * (1 + std::abs(H(off + r, off + col))));
        }
      }
    }
    for (int i = 0; i < cs.nonnegative(); ++i) {
      EXPECT_NEAR(cs.OrthantH(i), H(i, i), 1e-12 * H(i, i));
    }
    // lambda is interior and s'z = lambda'lambda (trace of lambda o lambda).
    EXPECT_TRUE(cs.IsInterior(cs.lambda()));
    EXPECT_NEAR(s.dot(z), lam.squaredNorm(), 1e-9 * s.dot(z));
  }
}

TEST(ConeSet, ScalingRefusesPointsOutsideTheCone) {
  ConeSet cs;
  Cones c;
  c.soc = {3};
  cs.Init(c);
  const double s[3] = {1.0, 1.0, 0.5};  // ||u|| > t
  const double z[3] = {1.0, 0.0, 0.0};
  EXPECT_FALSE(cs.UpdateScaling(s, z));
  const double s2[3] = {1.0, 0.2, 0.1};
  EXPECT_TRUE(cs.UpdateScaling(s2, z));
}

TEST(ConeSet, JordanProductAndDivision) {
  std::mt19937 rng(3);
  ConeSet cs;
  cs.Init(TestCones());
  const Vec s = RandomInterior(TestCones(), rng);
  const Vec z = RandomInterior(TestCones(), rng);
  ASSERT_TRUE(cs.UpdateScaling(s.data(), z.data()));
  std::normal_distribution<double> g(0.0, 1.0);
  const int m = cs.rows();
  const Vec v = Vec::NullaryExpr(m, [&]() { return g(rng); });
  Vec w(m), back(m);
  cs.DivideByLambda(v.data(), w.data());
  cs.Product(cs.lambda(), w.data(), back.data());
  EXPECT_LT((back - v).lpNorm<Eigen::Infinity>(), 1e-10 * (1 + v.norm()));
  // Identity element: e o x = x.
  Vec e = Vec::Zero(m);
  cs.AddIdentity(e.data(), 1.0);
  cs.Product(e.data(), v.data(), back.data());
  EXPECT_LT((back - v).lpNorm<Eigen::Infinity>(), 1e-15);
  // Centrality: at s = z = e the scaled point is e and mu = 1.
  ASSERT_TRUE(cs.UpdateScaling(e.data(), e.data()));
  for (int i = 0; i < m; ++i) EXPECT_NEAR(cs.lambda()[i], e[i], 1e-15);
}

// Bisection reference for the step to the boundary.
double BisectStep(const ConeSet& cs, const Vec& x, const Vec& dx, double amax) {
  auto inside = [&](double a) {
    const Vec y = x + a * dx;
    return cs.Margin(y.data()) >= 0.0;
  };
  if (inside(amax)) return amax;
  double lo = 0.0, hi = amax;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (inside(mid) ? lo : hi) = mid;
  }
  return lo;
}

TEST(ConeSet, StepToBoundaryMatchesBisection) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  ConeSet cs;
  cs.Init(TestCones());
  int limited = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec x = RandomInterior(TestCones(), rng);
    const Vec dx = Vec::NullaryExpr(cs.rows(), [&]() { return 3.0 * g(rng); });
    const double a = cs.StepLength(x.data(), dx.data(), 10.0);
    const double ref = BisectStep(cs, x, dx, 10.0);
    // The closed form loses up to sqrt(eps) near tangency; what matters is
    // that the fraction-to-boundary step stays interior.
    EXPECT_NEAR(a, ref, 1e-7 * (1.0 + ref)) << "trial " << trial;
    const Vec inner = x + 0.99 * a * dx;
    EXPECT_TRUE(cs.IsInterior(inner.data())) << "trial " << trial;
    if (a < 10.0) ++limited;
  }
  EXPECT_GT(limited, 100);  // the test exercises the boundary, not the cap
}

TEST(ConeSet, StepToBoundaryDegenerateCases) {
  // Direction along the boundary ray from the apex side: t and u grow equally.
  const double x[3] = {2.0, 1.0, 0.0};
  const double d1[3] = {1.0, 1.0, 0.0};  // a = 0, b > 0: never leaves
  EXPECT_DOUBLE_EQ(SocStepLength(x, d1, 3, 5.0), 5.0);
  const double d2[3] = {-1.0, 0.0, 0.0};  // t shrinks to ||u|| = 1 at alpha 1
  EXPECT_NEAR(SocStepLength(x, d2, 3, 5.0), 1.0, 1e-12);
  const double d3[3] = {0.0, 0.0, 0.0};
  EXPECT_DOUBLE_EQ(SocStepLength(x, d3, 3, 5.0), 5.0);
  // Point on the boundary moving outwards: zero step.
  const double xb[3] = {1.0, 1.0, 0.0};
  const double d4[3] = {0.0, 1.0, 0.0};
  EXPECT_NEAR(SocStepLength(xb, d4, 3, 5.0), 0.0, 1e-12);
}

TEST(ConeSet, ExpansionReproducesDenseBlock) {
  std::mt19937 rng(5);
  Cones c;
  c.soc = {6, 25};
  ConeSet cs;
  cs.Init(c);
  for (int trial = 0; trial < 10; ++trial) {
    const Vec s = RandomInterior(c, rng);
    const Vec z = RandomInterior(c, rng);
    ASSERT_TRUE(cs.UpdateScaling(s.data(), z.data()));
    for (int i = 0; i < cs.num_soc(); ++i) {
      const int k = cs.soc_dim(i);
      double d, u0, u1, v1;
      ASSERT_TRUE(cs.SocExpansion(i, &d, &u0, &u1, &v1));
      const double* w = cs.SocW(i);
      Vec u(k), v(k);
      u[0] = u0;
      v[0] = 0.0;
      for (int r = 1; r < k; ++r) {
        u[r] = u1 * w[r];
        v[r] = v1 * w[r];
      }
      Mat D = Mat::Identity(k, k);
      D(0, 0) = d;
      const double e2 = cs.SocEta(i) * cs.SocEta(i);
      const Mat Hexp = e2 * (D + u * u.transpose() - v * v.transpose());
      for (int r = 0; r < k; ++r) {
        for (int col = 0; col < k; ++col) {
          EXPECT_NEAR(Hexp(r, col), cs.SocH(i, r, col),
                      1e-9 * (1 + std::abs(Hexp(r, col))));
        }
      }
    }
  }
}

TEST(ConeSet, ShiftToInterior) {
  Cones c;
  c.nonnegative = 2;
  c.soc = {3};
  ConeSet cs;
  cs.Init(c);
  Vec x(5);
  x << -3.0, 0.5, 0.0, 4.0, 0.0;
  cs.ShiftToInterior(x.data());
  EXPECT_TRUE(cs.IsInterior(x.data()));
  EXPECT_GE(cs.Margin(x.data()), 1.0 - 1e-12);
  EXPECT_EQ(cs.degree(), 3);
}

}  // namespace
}  // namespace vertiplan::conic
