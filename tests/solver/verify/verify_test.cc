#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "solver/verify/certificate.h"
#include "solver/verify/rk45.h"
#include "tests/solver/transcription/linear_model.h"

namespace vertiplan::verify {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST(Rk45, MatchesTheExponentialAndTheHarmonicOscillator) {
  Rhs decay = [](double, const VectorXd& x, VectorXd& xd) { xd = -x; };
  VectorXd x = VectorXd::Ones(1);
  double h = 0.0;
  Rk45Stats st;
  IntegrateRk45(decay, 0.0, 5.0, x, h, {}, &st);
  EXPECT_TRUE(st.ok);
  EXPECT_NEAR(x[0], std::exp(-5.0), 1e-10);
  Rhs osc = [](double, const VectorXd& y, VectorXd& yd) {
    yd.resize(2);
    yd << y[1], -y[0];
  };
  VectorXd y(2);
  y << 1.0, 0.0;
  h = 0.0;
  IntegrateRk45(osc, 0.0, 10.0, y, h, {}, &st);
  EXPECT_NEAR(y[0], std::cos(10.0), 1e-9);
  EXPECT_NEAR(y[1], -std::sin(10.0), 1e-9);
}

// Double integrator with u linear in t: p = t^3/3 - ..., exact polynomials.
struct Fixture {
  ocp::MultiPhaseProblem prob;
  ocp::Trajectory traj;
  Fixture() {
    const double inf = std::numeric_limits<double>::infinity();
    MatrixXd A(2, 2), B(2, 1);
    A << 0, 1, 0, 0;
    B << 0, 1;
    ocp::Phase ph;
    ph.name = "only";
    ph.model = std::make_shared<testing::LinearModel>(A, B);
    ph.parameters = VectorXd(0);
    ph.duration = ocp::Duration::Fixed(1.0);
    ph.initial = ocp::BoundaryCondition::Fixed(VectorXd::Zero(2));
    ph.final = ocp::BoundaryCondition::Fixed(Eigen::Vector2d(1.0, 0.0));
    ph.state_lower = VectorXd::Constant(2, -inf);
    ph.state_upper = VectorXd::Constant(2, inf);
    ph.control_lower = VectorXd::Constant(1, -10.0);
    ph.control_upper = VectorXd::Constant(1, 10.0);
    prob.phases.push_back(ph);
    // u = 6 - 12 t, v = 6t - 6t^2, p = 3t^2 - 2t^3: (0,0) -> (1,0).
    ocp::PhaseTrajectory pt;
    const int n = 5;
    pt.t = VectorXd::LinSpaced(n, 0.0, 1.0);
    pt.x.resize(2, n);
    pt.u.resize(1, n);
    for (int k = 0; k < n; ++k) {
      const double t = pt.t[k];
      pt.x(0, k) = 3 * t * t - 2 * t * t * t;
      pt.x(1, k) = 6 * t - 6 * t * t;
      pt.u(0, k) = 6 - 12 * t;
    }
    traj.phases.push_back(pt);
  }
};

TEST(Certificate, ExactPlanPassesAndAPerturbedOneIsMeasured) {
  Fixture f;
  const Certificate c = Verify(f.prob, f.traj, {});
  EXPECT_TRUE(c.passed) << c.message;
  EXPECT_LT(c.terminal_error.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(c.max_node_deviation.maxCoeff(), 1e-9);
  EXPECT_EQ(c.max_bound_violation_rel, 0.0);
  // A constant control offset d over 1 s moves the end by (d/2, d).
  const double d = 0.01;
  f.traj.phases[0].u.array() += d;
  const Certificate c2 = Verify(f.prob, f.traj, {});
  EXPECT_NEAR(c2.terminal_error[0], d / 2, 1e-9);
  EXPECT_NEAR(c2.terminal_error[1], d, 1e-9);
  VerifyOptions strict;
  strict.terminal_tolerance = Eigen::Vector2d(1e-3, 1e-3);
  const Certificate c3 = Verify(f.prob, f.traj, strict);
  EXPECT_FALSE(c3.passed);
  EXPECT_NE(c3.message.find("terminal x0"), std::string::npos) << c3.message;
}

TEST(Certificate, CatchesABoundViolatedBetweenNodes) {
  Fixture f;
  // v peaks at 1.5 at t = 0.5; with 5 nodes that is a node, so use 4 nodes
  // (t = 0, 1/3, 2/3, 1) where v = 4/3 at the nodes, 1.5 in between.
  ocp::PhaseTrajectory& pt = f.traj.phases[0];
  const int n = 4;
  pt.t = VectorXd::LinSpaced(n, 0.0, 1.0);
  pt.x.resize(2, n);
  pt.u.resize(1, n);
  for (int k = 0; k < n; ++k) {
    const double t = pt.t[k];
    pt.x(0, k) = 3 * t * t - 2 * t * t * t;
    pt.x(1, k) = 6 * t - 6 * t * t;
    pt.u(0, k) = 6 - 12 * t;
  }
  f.prob.phases[0].state_upper[1] = 1.4;
  const Certificate c = Verify(f.prob, f.traj, {});
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.worst_constraint, "only/x1 bound");
  EXPECT_NEAR(c.max_bound_violation_rel, (1.5 - 1.4) / 1.4, 2e-3);
  EXPECT_EQ(c.max_bound_violation_planned_rel, 0.0);  // nodes are inside
}

}  // namespace
}  // namespace vertiplan::verify
