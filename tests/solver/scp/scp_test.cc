#include <gtest/gtest.h>

#include <memory>

#include "solver/missions/cruise_descent.h"
#include "solver/models/ehang184.h"
#include "solver/scp/engine.h"
#include "solver/scp/subproblem.h"
#include "solver/transcription/first_order_hold.h"
#include "solver/transcription/foh.h"
#include "solver/transcription/trapezoidal.h"
#include "tests/solver/transcription/linear_model.h"

namespace vertiplan::scp {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Double integrator, min 1/2 int u^2 from (0, 0) to (1, 0) in 1 s.
ocp::MultiPhaseProblem DoubleIntegrator() {
  const double inf = std::numeric_limits<double>::infinity();
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  ocp::MultiPhaseProblem prob;
  ocp::Phase ph;
  ph.name = "only";
  ph.model = std::make_shared<testing::LinearModel>(A, B);
  ph.parameters = VectorXd(0);
  ph.duration = ocp::Duration::Fixed(1.0);
  ph.initial = ocp::BoundaryCondition::Fixed(VectorXd::Zero(2));
  ph.final = ocp::BoundaryCondition::Fixed(Eigen::Vector2d(1.0, 0.0));
  ph.state_lower = VectorXd::Constant(2, -inf);
  ph.state_upper = VectorXd::Constant(2, inf);
  ph.control_lower = VectorXd::Constant(1, -inf);
  ph.control_upper = VectorXd::Constant(1, inf);
  ocp::QuadraticForm q{MatrixXd::Zero(3, 3), VectorXd::Zero(3), 0.0};
  q.W(2, 2) = 1.0;
  ph.running_cost = std::make_shared<ocp::QuadraticRunningCost>(q);
  prob.phases.push_back(ph);
  return prob;
}

Options LooseOptions(Mode mode) {
  Options o;
  o.mode = mode;
  o.max_iterations = 10;
  o.trust_region_state = {VectorXd::Constant(2, 1e3)};
  o.trust_region_duration = {1.0};
  o.tolerance_state = {VectorXd::Constant(2, 1e-9)};
  o.tolerance_duration = {1e-9};
  return o;
}

template <class T>
void SolvesLinearProblemInOneStep(Mode mode, int max_iterations) {
  const auto prob = DoubleIntegrator();
  T tr(prob, transcription::Mesh::Uniform({20}));
  const VectorXd z0 = VectorXd::Zero(tr.num_variables()).eval();
  VectorXd z = z0;
  z[tr.layout().duration(0)] = 1.0;
  const Result r = Solve(tr, z, LooseOptions(mode));
  ASSERT_EQ(r.status, Status::kConverged) << r.message;
  // The first subproblem is exact; the second only confirms (zero step). In
  // robust mode the proximal term takes a few more.
  EXPECT_LE(r.iterations, max_iterations);
  EXPECT_LT(r.history.back().step_state.maxCoeff(), 1e-6);
  const auto& lay = tr.layout();
  const int last = lay.num_nodes(0) - 1;
  EXPECT_NEAR(r.z[lay.state(0, last)], 1.0, 1e-7);
  EXPECT_LT(r.max_defect, 1e-7);
  // Optimal control of the continuous problem: u = 6 - 12 t (the trapezoid
  // cost quadrature moves the end nodes a little).
  for (int k = 1; k < last; ++k) {
    const double t = tr.mesh().tau[0][k];
    EXPECT_NEAR(r.z[lay.control(0, k)], 6.0 - 12.0 * t, 0.1) << k;
  }
  EXPECT_NEAR(r.cost, 6.0, 0.1);  // 1/2 int (6 - 12t)^2 dt = 6
}

TEST(Scp, LinearDynamicsConvergeAfterOneSubproblemPaperTrapezoidal) {
  SolvesLinearProblemInOneStep<transcription::Trapezoidal>(Mode::kPaper, 2);
}
TEST(Scp, LinearDynamicsConvergeAfterOneSubproblemRobustFoh) {
  SolvesLinearProblemInOneStep<transcription::FirstOrderHold>(Mode::kRobust, 5);
}

// Inexact subproblems on a convex problem from a guess with defects (the
// position ramps with zero velocity): the loose first steps are taken, the
// run ends on a subproblem solved in full, at the optimum of the loop that
// solves every subproblem in full.
TEST(Scp, InexactSubproblemsEndOnAFullSolveAtTheSameOptimum) {
  const auto prob = DoubleIntegrator();
  transcription::FirstOrderHold tr(prob, transcription::Mesh::Uniform({20}));
  const auto& lay = tr.layout();
  VectorXd z0 = VectorXd::Zero(tr.num_variables());
  z0[lay.duration(0)] = 1.0;
  for (int k = 0; k < lay.num_nodes(0); ++k) {
    z0[lay.state(0, k)] = tr.mesh().tau[0][k];
  }
  Options o = LooseOptions(Mode::kRobust);
  o.inexact_defect_fraction = 1.0;
  o.inexact_max_tolerance = 1e-2;
  const Result r = Solve(tr, z0, o);
  Options exact = o;
  exact.inexact_defect_fraction = 0.0;
  const Result r0 = Solve(tr, z0, exact);
  ASSERT_EQ(r.status, Status::kConverged) << r.message;
  ASSERT_EQ(r0.status, Status::kConverged) << r0.message;
  EXPECT_GT(r.history.front().subproblem_tolerance, 0.0);
  EXPECT_EQ(r.history.back().subproblem_tolerance, 0.0);
  for (const IterationRecord& h : r0.history) {
    EXPECT_EQ(h.subproblem_tolerance, 0.0);
  }
  EXPECT_NEAR(r.cost / r0.cost, 1.0, 1e-6);
  EXPECT_NEAR(r.cost, 6.0, 0.1);  // 1/2 int (6 - 12t)^2 dt = 6
  EXPECT_LT(r.max_defect, 1e-7);
  // With a stopping test (65) that any step meets, the exact loop stops
  // after its first subproblem; the inexact one takes that step but judges
  // convergence on the next subproblem, solved in full.
  for (Options* p : {&o, &exact}) {
    p->tolerance_state = {VectorXd::Constant(2, 1e3)};
    p->tolerance_duration = {1e3};
  }
  const Result a = Solve(tr, z0, o);
  const Result a0 = Solve(tr, z0, exact);
  ASSERT_EQ(a.status, Status::kConverged) << a.message;
  ASSERT_EQ(a0.status, Status::kConverged) << a0.message;
  EXPECT_EQ(a0.iterations, 1);
  ASSERT_EQ(a.iterations, 2);
  EXPECT_GT(a.history[0].subproblem_tolerance, 0.0);
  EXPECT_TRUE(a.history[0].accepted);
  EXPECT_LT(a.history[0].max_defect, o.defect_tolerance);
  EXPECT_EQ(a.history[1].subproblem_tolerance, 0.0);
}

TEST(Scp, InvalidOptionsAreReportedNotThrown) {
  const auto prob = DoubleIntegrator();
  transcription::Trapezoidal tr(prob, transcription::Mesh::Uniform({4}));
  Options o = LooseOptions(Mode::kRobust);
  o.shrink = 2.0;
  const Result r = Solve(tr, VectorXd::Ones(tr.num_variables()), o);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("shrink"), std::string::npos) << r.message;
  Options o3 = LooseOptions(Mode::kRobust);
  o3.endgame_safety = 0.0;
  const Result r3 = Solve(tr, VectorXd::Ones(tr.num_variables()), o3);
  EXPECT_EQ(r3.status, Status::kInvalidInput);
  EXPECT_NE(r3.message.find("endgame_safety"), std::string::npos);
  o3 = LooseOptions(Mode::kRobust);
  o3.infeasible_defect = o3.defect_tolerance;
  EXPECT_NE(Solve(tr, VectorXd::Ones(tr.num_variables()), o3)
                .message.find("infeasible_defect"),
            std::string::npos);
  const Result r2 = Solve(tr, VectorXd::Ones(3), LooseOptions(Mode::kPaper));
  EXPECT_EQ(r2.status, Status::kInvalidInput);
  EXPECT_FALSE(HasIterate(r2.status));
}

TEST(Scp, CancellationIsPolledEveryIteration) {
  const auto spec = missions::CruiseDescentSpec::Scenario1();
  const auto setup = missions::BuildCruiseDescent(spec);
  transcription::Trapezoidal tr(setup.problem, setup.mesh);
  Options o;
  o.mode = Mode::kPaper;
  o.trust_region_state = setup.trust_region_state;
  o.trust_region_duration = setup.trust_region_duration;
  o.tolerance_state = setup.tolerance_state;
  o.tolerance_duration = setup.tolerance_duration;
  int seen = 0;
  Control c;
  c.on_iteration = [&](const IterationRecord&) { ++seen; };
  c.should_cancel = [&] { return seen >= 2; };
  const Result r = Solve(tr, tr.FromTrajectory(setup.guess), o, c);
  EXPECT_EQ(r.status, Status::kCancelled);
  EXPECT_EQ(r.history.size(), 2u);
  EXPECT_TRUE(HasIterate(r.status));
  Control late;
  late.deadline = std::chrono::steady_clock::now();
  EXPECT_EQ(Solve(tr, tr.FromTrajectory(setup.guess), o, late).status,
            Status::kDeadline);
}

// In-place updates give the same data as a fresh assembly at the new point.
TEST(Subproblem, UpdateInPlaceEqualsFreshAssembly) {
  const auto setup =
      missions::BuildCruiseDescent(missions::CruiseDescentSpec::Scenario2());
  transcription::FirstOrderHold tr(setup.problem, setup.mesh);
  Options o;
  o.trust_region_state = setup.trust_region_state;
  o.trust_region_duration = setup.trust_region_duration;
  o.tolerance_state = setup.tolerance_state;
  o.tolerance_duration = setup.tolerance_duration;
  const VectorXd z0 = tr.FromTrajectory(setup.guess);
  VectorXd z1 = z0;
  z1 += 0.001 * tr.variable_scale();
  Subproblem updated(tr, o), fresh(tr, o);
  tr.Linearize(z0);
  updated.Assemble(z0, 1.0);
  const long nnz = updated.problem().A.nonZeros();
  tr.Linearize(z1);
  updated.Assemble(z1, 0.5);
  fresh.Assemble(z0, 1.0);  // same cost scale as `updated`
  fresh.Assemble(z1, 0.5);
  const auto& a = updated.problem();
  const auto& b = fresh.problem();
  EXPECT_EQ(a.A.nonZeros(), nnz);
  EXPECT_LT((MatrixXd(a.A) - MatrixXd(b.A)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((MatrixXd(a.G) - MatrixXd(b.G)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((MatrixXd(a.P) - MatrixXd(b.P)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.b - b.b).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((a.h - b.h).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.q - b.q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(a.Validate(), "");
  // And they changed: the reference moved.
  Subproblem at0(tr, o);
  tr.Linearize(z0);
  at0.Assemble(z0, 1.0);
  EXPECT_GT((at0.problem().h - a.h).cwiseAbs().maxCoeff(), 1e-6);
}

// The fixed-size eVTOL kernels (4 states, 2 or 3 controls) and the generic
// dynamic one compute the same interval: flow, sensitivities and the
// continuous-time bound integrals (here with z above its bound and Vx near
// its own, so both integrals are nonzero).
TEST(FohKernel, FixedSizeEhangKernelsAgreeWithTheDynamicOne) {
  using transcription::FohDiscretizer;
  using transcription::FohInterval;
  using transcription::FohStorage;
  for (bool with_u3 : {false, true}) {
    const models::Ehang184 m({}, with_u3);
    const int nu = m.num_controls();
    transcription::StateBoxConstraint box(
        {0, 1, 2, 3}, Eigen::Vector4d(0, 0, -27.78, -27.78),
        Eigen::Vector4d(20000, 500, 14.0, 27.78),
        Eigen::Vector4d(1000, 100, 10, 10));
    box.set_margin(1e-3);
    FohDiscretizer fix(m, VectorXd(0), 16, &box, FohStorage::kAuto);
    FohDiscretizer dyn(m, VectorXd(0), 16, &box, FohStorage::kDynamic);
    EXPECT_TRUE(fix.fixed_size());
    EXPECT_FALSE(dyn.fixed_size());
    const Eigen::Vector4d x(100.0, 499.0, 13.9, 0.4);
    VectorXd uk = VectorXd::Zero(nu), uk1 = VectorXd::Zero(nu);
    uk << 300.0, 2400.0;
    uk1 << -100.0, 2300.0;
    if (with_u3) {
      uk[2] = 1.1 * uk.head(2).squaredNorm();
      uk1[2] = 1.1 * uk1.head(2).squaredNorm();
    }
    FohInterval a, b;
    fix.Discretize(x, uk, uk1, 29.0, &a);
    dyn.Discretize(x, uk, uk1, 29.0, &b);
    auto rel = [](const auto& p, const auto& q) {
      return (p - q).cwiseAbs().maxCoeff() /
             std::max(1.0, q.cwiseAbs().maxCoeff());
    };
    EXPECT_LT(rel(a.x_end, b.x_end), 1e-12);
    EXPECT_LT(rel(a.A, b.A), 1e-12);
    EXPECT_LT(rel(a.Bm, b.Bm), 1e-12);
    EXPECT_LT(rel(a.Bp, b.Bp), 1e-12);
    EXPECT_LT(rel(a.z, b.z), 1e-12);
    ASSERT_EQ(a.y_end.size(), 8);
    EXPECT_GT(a.y_end[3], 0.0);  // z above 500 m
    EXPECT_GT(a.y_end[5], 0.0);  // Vx above 14 m/s
    EXPECT_LT(rel(a.y_end, b.y_end), 1e-12);
    EXPECT_LT(rel(a.Ac, b.Ac), 1e-12);
    EXPECT_LT(rel(a.Bcm, b.Bcm), 1e-12);
    EXPECT_LT(rel(a.Bcp, b.Bcp), 1e-12);
    EXPECT_LT(rel(a.zc, b.zc), 1e-12);
    VectorXd ea, eb, ya, yb;
    fix.Propagate(x, uk, uk1, 29.0, &ea, &ya);
    dyn.Propagate(x, uk, uk1, 29.0, &eb, &yb);
    EXPECT_LT(rel(ea, eb), 1e-12);
    EXPECT_LT(rel(ya, yb), 1e-12);
    EXPECT_LT(rel(ea, a.x_end), 1e-12);
  }
}

}  // namespace
}  // namespace vertiplan::scp
