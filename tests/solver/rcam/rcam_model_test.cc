#include <gtest/gtest.h>

#include <cmath>

#include "solver/models/rcam.h"
#include "solver/models/rcam_trim.h"
#include "tests/support/model_finite_differences.h"

namespace vertiplan::models {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using I = RcamIndex;
constexpr double kDeg = M_PI / 180.0;

using test_support::ModelFiniteDifferences;

VectorXd SampleState(int trial) {
  VectorXd x(I::kNumStates);
  x << -3000.0 + 10 * trial, 200.0, -800.0, 95.0 + trial, 2.0 - trial,
      3.0 + 0.5 * trial, (5.0 - trial) * kDeg, (2.0 + trial) * kDeg,
      (30.0 * trial - 40.0) * kDeg, 0.02 * trial, -0.03, 0.01 + 0.01 * trial,
      0.06;
  return x;
}

VectorXd SampleInput(int trial) {
  VectorXd u(I::kNumControls);
  u << (2.0 - trial) * kDeg, -8.0 * kDeg, (1.0 + trial) * kDeg, 0.07;
  return u;
}

class RcamJacobian : public ::testing::TestWithParam<RcamForceAxes> {};

TEST_P(RcamJacobian, FixedAdMatchesFiniteDifferencesAndDynamicAd) {
  RcamParameters prm;
  prm.force_axes = GetParam();
  prm.wind_ned_mps = Eigen::Vector3d(1.0, -4.0, 0.5);
  const Rcam m(prm);
  const int nx = m.num_states(), nu = m.num_controls();
  for (int trial = 0; trial < 5; ++trial) {
    const VectorXd x = SampleState(trial), u = SampleInput(trial);
    VectorXd f(nx), f_ad(nx), f_plain(nx);
    MatrixXd A(nx, nx), B(nx, nu), A_ad(nx, nx), B_ad(nx, nu), Afd, Bfd;
    m.Linearize(x, u, VectorXd(0), f, A, B);
    m.ocp::DynamicsModel::Linearize(x, u, VectorXd(0), f_ad, A_ad, B_ad);
    m.Evaluate(x, u, VectorXd(0), f_plain);
    ModelFiniteDifferences(m, x, u, &Afd, &Bfd);
    EXPECT_LT((f - f_plain).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((A - A_ad).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((B - B_ad).cwiseAbs().maxCoeff(), 1e-12);
    for (int r = 0; r < nx; ++r) {
      for (int c = 0; c < nx; ++c) {
        EXPECT_NEAR(A(r, c), Afd(r, c),
                    1e-6 * std::max(1.0, std::abs(Afd(r, c))))
            << "A(" << r << "," << c << ") trial " << trial;
      }
      for (int c = 0; c < nu; ++c) {
        EXPECT_NEAR(B(r, c), Bfd(r, c),
                    1e-6 * std::max(1.0, std::abs(Bfd(r, c))))
            << "B(" << r << "," << c << ") trial " << trial;
      }
    }
    // The structural pattern covers every nonzero.
    Eigen::MatrixXi PA(nx, nx), PB(nx, nu);
    m.JacobianPattern(PA, PB);
    for (int r = 0; r < nx; ++r) {
      for (int c = 0; c < nx; ++c) {
        if (PA(r, c) == 0) {
          EXPECT_EQ(A(r, c), 0.0) << r << "," << c;
        }
      }
      for (int c = 0; c < nu; ++c) {
        if (PB(r, c) == 0) {
          EXPECT_EQ(B(r, c), 0.0) << r << "," << c;
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Axes, RcamJacobian,
                         ::testing::Values(RcamForceAxes::kWind,
                                           RcamForceAxes::kStability));

TEST(RcamModel, SecondOrderAdAgreesWithFirstOrder) {
  const Rcam m;
  const VectorXd x = SampleState(2), u = SampleInput(2);
  const int nx = m.num_states(), nu = m.num_controls(), n = nx + nu;
  ocp::Ad2Vector xa(nx), ua(nu), pa(0), out(nx);
  for (int i = 0; i < n; ++i) {
    ocp::Ad1 v(i < nx ? x[i] : u[i - nx], VectorXd::Unit(n, i));
    ocp::Ad1Vector d = ocp::Ad1Vector::Zero(n);
    for (int k = 0; k < n; ++k)
      d[k] = ocp::Ad1(k == i ? 1.0 : 0.0, VectorXd::Zero(n));
    if (i < nx) {
      xa[i] = ocp::Ad2(v, d);
    } else {
      ua[i - nx] = ocp::Ad2(v, d);
    }
  }
  m.Evaluate(xa, ua, pa, out);
  VectorXd f(nx);
  MatrixXd A(nx, nx), B(nx, nu);
  m.Linearize(x, u, VectorXd(0), f, A, B);
  for (int r = 0; r < nx; ++r) {
    EXPECT_NEAR(out[r].value().value(), f[r], 1e-12);
    for (int c = 0; c < n; ++c) {
      const double ref = c < nx ? A(r, c) : B(r, c - nx);
      EXPECT_NEAR(out[r].derivatives()[c].value(), ref,
                  1e-10 * std::max(1.0, std::abs(ref)));
    }
  }
}

// Lum's published straight-and-level trim (clum/YouTube Controls28), which is
// below the stall switch so the linear-lift variant reproduces it.
TEST(RcamModel, PublishedLumTrimIsAnEquilibrium) {
  RcamParameters prm;
  prm.force_axes = RcamForceAxes::kStability;
  const Rcam m(prm);
  VectorXd x = VectorXd::Zero(I::kNumStates),
           u = VectorXd::Zero(I::kNumControls);
  x[I::kU] = 84.9905;
  x[I::kW] = 1.27132;
  x[I::kTheta] = 0.0149573;
  x[I::kDeltaT] = 0.0820834;
  u[I::kElevator] = -0.178008;
  u[I::kThrottleCmd] = 0.0820834;
  VectorXd f(I::kNumStates);
  m.Evaluate(x, u, VectorXd(0), f);
  EXPECT_LT(f.segment(I::kU, 9).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_NEAR(f[I::kPn], 85.0, 1e-3);  // ground speed = airspeed, no wind
  EXPECT_NEAR(f[I::kPd], 0.0, 1e-4);
}

struct TrimCase {
  bool engine_moment;
  double V, gamma_deg, alpha, elevator, throttle;
};

class RcamTrimTable : public ::testing::TestWithParam<TrimCase> {};

// The reference note's section 4 table (cases A and B).
TEST_P(RcamTrimTable, ReproducesReferenceTrim) {
  const TrimCase c = GetParam();
  RcamParameters prm;
  prm.engine_moment = c.engine_moment;
  const Rcam m(prm);
  const RcamTrim t = TrimWingsLevel(m, c.V, c.gamma_deg * kDeg);
  ASSERT_TRUE(t.converged);
  EXPECT_LT(t.max_residual, 1e-9);
  EXPECT_NEAR(t.alpha, c.alpha, 5e-5);
  EXPECT_NEAR(t.elevator, c.elevator, 5e-5);
  EXPECT_NEAR(t.throttle, c.throttle, 5e-6);
  // Flight path: pdot_D = -V sin(gamma).
  VectorXd f(I::kNumStates);
  m.Evaluate(t.x, t.u, VectorXd(0), f);
  EXPECT_NEAR(f[I::kPd], -c.V * std::sin(c.gamma_deg * kDeg), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    Section4, RcamTrimTable,
    ::testing::Values(TrimCase{true, 100, 0, -0.03641, -0.13109, 0.09774},
                      TrimCase{true, 80, 0, 0.03860, -0.19929, 0.07908},
                      TrimCase{true, 80, -3, 0.03983, -0.20834, 0.05325},
                      TrimCase{false, 100, 0, -0.03376, -0.15267, 0.09837},
                      TrimCase{false, 80, 0, 0.04191, -0.22653, 0.08005},
                      TrimCase{false, 80, -3, 0.04209, -0.22670, 0.05391}));

TEST(RcamModel, WindAddsToGroundVelocityOnly) {
  RcamParameters a, b;
  b.wind_ned_mps = Eigen::Vector3d(0.0, 5.0, 0.0);
  const Rcam ma(a), mb(b);
  const VectorXd x = SampleState(1), u = SampleInput(1);
  VectorXd fa(I::kNumStates), fb(I::kNumStates);
  ma.Evaluate(x, u, VectorXd(0), fa);
  mb.Evaluate(x, u, VectorXd(0), fb);
  EXPECT_NEAR(fb[I::kPe] - fa[I::kPe], 5.0, 1e-12);
  EXPECT_LT((fb.tail(10) - fa.tail(10)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(RcamModel, ValidateNamesTheBadField) {
  RcamParameters p;
  EXPECT_EQ(p.Validate(), "");
  p.mass_kg = -1.0;
  EXPECT_NE(p.Validate().find("mass_kg"), std::string::npos);
  p = {};
  p.jxz = 100.0;
  EXPECT_NE(p.Validate().find("jxz"), std::string::npos);
}

}  // namespace
}  // namespace vertiplan::models
