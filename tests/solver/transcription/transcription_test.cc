#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "solver/missions/cruise_descent.h"
#include "solver/transcription/first_order_hold.h"
#include "solver/transcription/trapezoidal.h"
#include "tests/solver/transcription/linear_model.h"

namespace vertiplan::transcription {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

ocp::MultiPhaseProblem OnePhase(std::shared_ptr<const ocp::DynamicsModel> m) {
  const double inf = std::numeric_limits<double>::infinity();
  ocp::MultiPhaseProblem prob;
  ocp::Phase ph;
  ph.name = "only";
  ph.model = m;
  ph.parameters = VectorXd(0);
  ph.duration = ocp::Duration::Free(0.1, 10.0, 2.0);
  const int nx = m->num_states(), nu = m->num_controls();
  ph.initial = ocp::BoundaryCondition::Free(nx);
  ph.final = ocp::BoundaryCondition::Free(nx);
  ph.state_lower = VectorXd::Constant(nx, -inf);
  ph.state_upper = VectorXd::Constant(nx, inf);
  ph.control_lower = VectorXd::Constant(nu, -inf);
  ph.control_upper = VectorXd::Constant(nu, inf);
  prob.phases.push_back(ph);
  return prob;
}

Mesh Uneven() {
  Mesh m;
  VectorXd tau(8);
  tau << 0.0, 0.05, 0.2, 0.3, 0.55, 0.7, 0.9, 1.0;
  m.tau.push_back(tau);
  return m;
}

// Collects emitted coefficients densely.
struct DenseSink : EntrySink {
  MatrixXd J;
  void Add(int r, int c, double v) override { J(r, c) += v; }
};

TEST(Trapezoidal, ExactWhenTheRightHandSideIsLinearInTime) {
  // xdot = u with u = 2t: x = t^2 satisfies every trapezoidal defect.
  auto m = std::make_shared<testing::LinearModel>(MatrixXd::Zero(1, 1),
                                                  MatrixXd::Ones(1, 1));
  const auto prob = OnePhase(m);
  Trapezoidal tr(prob, Uneven());
  ASSERT_EQ(tr.Validate(), "");
  const double sigma = 3.0;
  VectorXd z = VectorXd::Zero(tr.num_variables());
  const auto& lay = tr.layout();
  for (int k = 0; k < lay.num_nodes(0); ++k) {
    const double t = sigma * tr.mesh().tau[0][k];
    z[lay.state(0, k)] = t * t;
    z[lay.control(0, k)] = 2.0 * t;
  }
  z[lay.duration(0)] = sigma;
  VectorXd d(tr.num_defects());
  tr.Defects(z, d);
  EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-12);
  // A quadratic control is not integrated exactly: the test can fail.
  for (int k = 0; k < lay.num_nodes(0); ++k) {
    const double t = sigma * tr.mesh().tau[0][k];
    z[lay.state(0, k)] = t * t * t;
    z[lay.control(0, k)] = 3.0 * t * t;
  }
  tr.Defects(z, d);
  EXPECT_GT(d.cwiseAbs().maxCoeff(), 1e-3);
}

TEST(FirstOrderHold, ExactOnALinearSystemAgainstTheMatrixExponential) {
  MatrixXd A(3, 3), B(3, 2);
  A << 0.0, 1.0, 0.0, -2.0, -0.3, 0.5, 0.1, 0.0, -1.0;
  B << 0.0, 0.0, 1.0, 0.2, 0.0, 1.0;
  auto m = std::make_shared<testing::LinearModel>(A, B);
  const auto prob = OnePhase(m);
  FirstOrderHoldOptions fo;
  fo.substeps = 64;
  FirstOrderHold tr(prob, Uneven(), fo);
  const auto& lay = tr.layout();
  const double sigma = 2.5;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  VectorXd z = VectorXd::Zero(tr.num_variables());
  z[lay.duration(0)] = sigma;
  for (int k = 0; k < lay.num_nodes(0); ++k) {
    for (int j = 0; j < 2; ++j) z[lay.control(0, k) + j] = U(rng);
  }
  // Exact propagation: w = [x; u; du/dt], w' = M w over each interval.
  VectorXd x(3);
  x << 1.0, -0.5, 0.25;
  z.segment(lay.state(0, 0), 3) = x;
  for (int k = 1; k < lay.num_nodes(0); ++k) {
    const double h = sigma * (tr.mesh().tau[0][k] - tr.mesh().tau[0][k - 1]);
    MatrixXd M = MatrixXd::Zero(7, 7);
    M.block(0, 0, 3, 3) = A;
    M.block(0, 3, 3, 2) = B;
    M.block(3, 5, 2, 2) = MatrixXd::Identity(2, 2);
    VectorXd w(7);
    const VectorXd u0 = z.segment(lay.control(0, k - 1), 2);
    const VectorXd u1 = z.segment(lay.control(0, k), 2);
    w << x, u0, (u1 - u0) / h;
    const MatrixXd E = (M * h).exp();
    x = (E * w).head(3);
    z.segment(lay.state(0, k), 3) = x;
  }
  VectorXd d(tr.num_defects());
  tr.Defects(z, d);
  EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-9);
  // The trapezoid is not exact here: the comparison can fail.
  Trapezoidal trap(prob, Uneven());
  VectorXd dt(trap.num_defects());
  trap.Defects(z, dt);
  EXPECT_GT(dt.cwiseAbs().maxCoeff(), 1e-4);
}

template <class T>
void LinearizationIsExactForLinearDynamicsAtFixedDuration() {
  MatrixXd A(2, 2), B(2, 1);
  A << 0.0, 1.0, -1.0, -0.2;
  B << 0.0, 1.0;
  auto m = std::make_shared<testing::LinearModel>(A, B);
  const auto prob = OnePhase(m);
  T tr(prob, Uneven());
  const int n = tr.num_variables();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  VectorXd zbar(n), z(n);
  for (int i = 0; i < n; ++i) {
    zbar[i] = U(rng);
    z[i] = U(rng);
  }
  zbar[tr.layout().duration(0)] = z[tr.layout().duration(0)] = 1.7;
  tr.Linearize(zbar);
  DenseSink sink;
  sink.J = MatrixXd::Zero(tr.num_defects(), n);
  VectorXd rhs(tr.num_defects());
  tr.EmitLinearizedDefects(zbar, 0, sink, rhs);
  VectorXd d(tr.num_defects());
  tr.Defects(z, d);
  EXPECT_LT((sink.J * z - rhs - d).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Trapezoidal, LinearisationExactForLinearDynamics) {
  LinearizationIsExactForLinearDynamicsAtFixedDuration<Trapezoidal>();
}
TEST(FirstOrderHold, LinearisationExactForLinearDynamics) {
  LinearizationIsExactForLinearDynamicsAtFixedDuration<FirstOrderHold>();
}

// Emitted defect Jacobian of the EHang mission vs central differences of
// the nonlinear defects, all columns (states, controls, durations).
template <class T>
void DefectJacobianMatchesFiniteDifferences(missions::Convexification conv) {
  auto spec = missions::CruiseDescentSpec::Scenario2();
  spec.cruise_segments = 6;
  spec.descent_segments = 5;
  spec.convexification = conv;
  const auto setup = missions::BuildCruiseDescent(spec);
  T tr(setup.problem, setup.mesh);
  VectorXd zbar = tr.FromTrajectory(setup.guess);
  std::mt19937 rng(11);
  // Small: the paper's V^2 drag law makes long shooting intervals diverge
  // when the vertical speed is pushed negative.
  std::uniform_real_distribution<double> U(-0.005, 0.005);
  for (int i = 0; i < zbar.size(); ++i) {
    zbar[i] += U(rng) * tr.variable_scale()[i];
  }
  tr.Linearize(zbar);
  DenseSink sink;
  sink.J = MatrixXd::Zero(tr.num_defects(), tr.num_variables());
  VectorXd rhs(tr.num_defects());
  tr.EmitLinearizedDefects(zbar, 0, sink, rhs);
  VectorXd dp(tr.num_defects()), dm(tr.num_defects()), d0(tr.num_defects());
  tr.Defects(zbar, d0);
  // At the reference the linearisation reproduces the defects.
  EXPECT_LT((sink.J * zbar - rhs - d0).cwiseAbs().maxCoeff(),
            1e-7 * (1.0 + d0.cwiseAbs().maxCoeff()));
  double worst = 0.0;
  for (int c = 0; c < tr.num_variables(); ++c) {
    const double h = 1e-6 * tr.variable_scale()[c];
    VectorXd zp = zbar, zm = zbar;
    zp[c] += h;
    zm[c] -= h;
    tr.Defects(zp, dp);
    tr.Defects(zm, dm);
    const VectorXd fd = (dp - dm) / (2 * h);
    for (int r = 0; r < tr.num_defects(); ++r) {
      const double scale = std::max(1.0, std::abs(fd[r]));
      worst = std::max(worst, std::abs(fd[r] - sink.J(r, c)) / scale);
    }
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(Trapezoidal, DefectJacobianMatchesFiniteDifferences) {
  DefectJacobianMatchesFiniteDifferences<Trapezoidal>(
      missions::Convexification::kQuadratic);
  DefectJacobianMatchesFiniteDifferences<Trapezoidal>(
      missions::Convexification::kRelaxed);
}
TEST(FirstOrderHold, DefectJacobianMatchesFiniteDifferences) {
  DefectJacobianMatchesFiniteDifferences<FirstOrderHold>(
      missions::Convexification::kQuadratic);
  DefectJacobianMatchesFiniteDifferences<FirstOrderHold>(
      missions::Convexification::kRelaxed);
}

// EvaluateCandidate() gives the candidate's defects and path rows as
// DefectsAndPathRows() does, leaves the cached linearisation alone until
// AcceptCandidate(), which then emits what Linearize(candidate) would.
template <class T>
void CandidateLinearisationIsHeldBackUntilAccepted() {
  auto spec = missions::CruiseDescentSpec::Scenario1();
  spec.cruise_segments = 5;
  spec.descent_segments = 4;
  const auto setup = missions::BuildCruiseDescent(spec);
  T tr(setup.problem, setup.mesh);
  const VectorXd zbar = tr.FromTrajectory(setup.guess);
  VectorXd zc = zbar;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-0.005, 0.005);
  for (int i = 0; i < zc.size(); ++i) zc[i] += U(rng) * tr.variable_scale()[i];
  // Climb between the first two nodes: a path-row violation to carry.
  zc[tr.layout().state(0, 0) + 3] = 2.0;
  const int nd = tr.num_defects(), ng = tr.num_path_rows();
  const int rows = nd + ng;
  auto emit = [&](const VectorXd& at) {
    DenseSink sink;
    sink.J = MatrixXd::Zero(rows, tr.num_variables());
    VectorXd rhs(rows);
    tr.EmitLinearizedDefects(at, 0, sink, rhs.head(nd));
    tr.EmitLinearizedPathRows(at, nd, sink, rhs.tail(ng));
    MatrixXd out(rows, tr.num_variables() + 1);
    out << sink.J, rhs;
    return out;
  };
  tr.Linearize(zbar);
  const MatrixXd at_bar = emit(zbar);
  tr.Linearize(zc);
  const MatrixXd at_c = emit(zc);
  ASSERT_GT((at_c - at_bar).cwiseAbs().maxCoeff(), 1e-6);

  tr.Linearize(zbar);
  VectorXd d(nd), g(ng), d0(nd), g0(ng);
  tr.EvaluateCandidate(zc, d, g);
  tr.DefectsAndPathRows(zc, d0, g0);
  EXPECT_LE((d - d0).cwiseAbs().maxCoeff(), 1e-12 * (1 + d0.norm()));
  if (ng > 0) {
    EXPECT_GT(g0.maxCoeff(), 0.0);
    EXPECT_LE((g - g0).cwiseAbs().maxCoeff(), 1e-12 * (1 + g0.norm()));
  }
  EXPECT_EQ((emit(zbar) - at_bar).cwiseAbs().maxCoeff(), 0.0);
  tr.AcceptCandidate();
  EXPECT_EQ((emit(zc) - at_c).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Trapezoidal, CandidateLinearisationIsHeldBackUntilAccepted) {
  CandidateLinearisationIsHeldBackUntilAccepted<Trapezoidal>();
}
TEST(FirstOrderHold, CandidateLinearisationIsHeldBackUntilAccepted) {
  CandidateLinearisationIsHeldBackUntilAccepted<FirstOrderHold>();
}

// Both row forms: on v (squared violation) and on sqrt(v) (the default).
class PathRows : public ::testing::TestWithParam<bool> {};

TEST_P(PathRows, DetectBetweenNodeViolationsAndHaveExactGradients) {
  auto spec = missions::CruiseDescentSpec::Scenario1();
  spec.cruise_segments = 4;
  spec.descent_segments = 4;
  const auto setup = missions::BuildCruiseDescent(spec);
  FirstOrderHoldOptions fo;
  fo.ctcs_row_scale = 1.0;
  fo.ctcs_root = GetParam();
  FirstOrderHold tr(setup.problem, setup.mesh, fo);
  ASSERT_EQ(tr.num_path_rows(), 8);
  VectorXd z = tr.FromTrajectory(setup.guess);
  VectorXd g(tr.num_path_rows());
  tr.PathRows(z, g);
  // The guess cruises at z_max with Vz = 0 and hover thrust: no violation
  // over the first interval, its row is -epsilon.
  EXPECT_LT(g[0], 0.0);
  // Climbing at the nodes of the first interval: z exceeds z_max in between
  // although both nodes sit on the bound.
  const auto& lay = tr.layout();
  z[lay.state(0, 0) + 3] = 2.0;
  z[lay.control(0, 0) + 1] += 300.0;
  tr.PathRows(z, g);
  EXPECT_GT(g[0], 1e-6);
  tr.Linearize(z);
  DenseSink sink;
  sink.J = MatrixXd::Zero(tr.num_path_rows(), tr.num_variables());
  VectorXd rhs(tr.num_path_rows());
  tr.EmitLinearizedPathRows(z, 0, sink, rhs);
  EXPECT_NEAR((sink.J * z - rhs)[0], g[0], 1e-9 * (1 + std::abs(g[0])));
  VectorXd gp(g.size()), gm(g.size());
  for (int c = 0; c < tr.num_variables(); ++c) {
    const double h = 1e-5 * tr.variable_scale()[c];
    VectorXd zp = z, zm = z;
    zp[c] += h;
    zm[c] -= h;
    tr.PathRows(zp, gp);
    tr.PathRows(zm, gm);
    const double fd = (gp[0] - gm[0]) / (2 * h);
    EXPECT_NEAR(sink.J(0, c), fd, 1e-5 * std::max(1.0, std::abs(fd)))
        << "column " << c;
  }
}

INSTANTIATE_TEST_SUITE_P(SquaredAndRoot, PathRows, ::testing::Bool());

// The sqrt form is first order in the violation: doubling a violation
// doubles the row (plus epsilon), where the squared form quadruples it.
TEST(FirstOrderHold, RootPathRowIsFirstOrderInTheViolation) {
  auto spec = missions::CruiseDescentSpec::Scenario1();
  spec.cruise_segments = 4;
  spec.descent_segments = 4;
  const auto setup = missions::BuildCruiseDescent(spec);
  FirstOrderHoldOptions fo;
  fo.ctcs_margin_fraction = 0.0;
  FirstOrderHold root(setup.problem, setup.mesh, fo);
  fo.ctcs_root = false;
  fo.ctcs_row_scale = 1.0;
  FirstOrderHold squared(setup.problem, setup.mesh, fo);
  const auto& lay = root.layout();
  VectorXd g(root.num_path_rows());
  auto row0 = [&](const FirstOrderHold& tr, double vz) {
    VectorXd z = tr.FromTrajectory(setup.guess);
    z[lay.state(0, 0) + 3] = vz;  // climbs out of z_max, back by the node
    tr.PathRows(z, g);
    return g[0];
  };
  const double e = std::sqrt(fo.ctcs_epsilon);
  const double r1 = row0(root, 0.01) + e, r2 = row0(root, 0.02) + e;
  EXPECT_GT(r1, 10.0 * e);
  EXPECT_NEAR(r2 / r1, 2.0, 0.05);
  const double s1 = row0(squared, 0.01) + fo.ctcs_epsilon;
  const double s2 = row0(squared, 0.02) + fo.ctcs_epsilon;
  EXPECT_NEAR(s2 / s1, 4.0, 0.2);
  EXPECT_NEAR(s1, r1 * r1, 1e-3 * s1);
}

TEST(Transcription, TrajectoryRoundTripAndTimes) {
  const auto setup =
      missions::BuildCruiseDescent(missions::CruiseDescentSpec::Scenario2());
  Trapezoidal tr(setup.problem, setup.mesh);
  const VectorXd z = tr.FromTrajectory(setup.guess);
  const ocp::Trajectory t = tr.ToTrajectory(z);
  ASSERT_EQ(t.Validate(setup.problem), "");
  EXPECT_DOUBLE_EQ(t.phases[1].end_time(), 1500.0);
  EXPECT_DOUBLE_EQ(t.phases[0].end_time(), t.phases[1].start_time());
  EXPECT_LT((tr.FromTrajectory(t) - z).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(t.phases[1].num_nodes(), 71);
}

}  // namespace
}  // namespace vertiplan::transcription
