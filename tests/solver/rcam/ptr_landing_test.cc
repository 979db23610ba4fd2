#include <gtest/gtest.h>

#include <cmath>

#include "solver/missions/runway_landing.h"
#include "solver/missions/runway_landing_study.h"
#include "solver/scp/ptr.h"
#include "solver/transcription/variable_layout.h"

namespace vertiplan::missions {
namespace {

using I = models::RcamIndex;

RunwayLandingSpec Scenario(const std::string& name) {
  RunwayLandingSpec s;
  EXPECT_TRUE(PaperScenario(name, &s)) << name;
  return s;
}

// Regression of scenario A (two-phase alignment, Table 2 settings, gamma 1):
// cost and iteration count as measured when this test was written, and the
// paper's Table 3 cost (11.9257) to 1 %.
TEST(RunwayLanding, ScenarioARegression) {
  const RunwayLandingSpec spec = Scenario("A");
  const RunwayLandingResult r = SolveRunwayLanding(spec);
  ASSERT_EQ(r.ptr.status, scp::Status::kConverged) << r.ptr.message;
  EXPECT_GE(r.ptr.iterations, 14);
  EXPECT_LE(r.ptr.iterations, 18);
  EXPECT_NEAR(r.ptr.objective, 11.9099, 2e-3);
  EXPECT_NEAR(r.ptr.objective, 11.9257, 0.01 * 11.9257);
  EXPECT_LT(r.ptr.virtual_control, spec.ptr.tolerance_virtual_control);
  EXPECT_LT(r.ptr.trust_region, spec.ptr.tolerance_trust_region);
  EXPECT_TRUE(r.certificate.passed) << r.certificate.message;
  EXPECT_LT(r.certificate.max_interval_defect_position_m, 0.5);
  // Final approach: starts at h_c, ends at the threshold, inside the cone at
  // every node.
  ASSERT_EQ(r.ptr.trajectory.num_phases(), 2);
  const ocp::PhaseTrajectory& fin = r.ptr.trajectory.phases[1];
  EXPECT_NEAR(-fin.x(I::kPd, 0), 500.0, 1e-3);
  EXPECT_LT(fin.x.col(fin.num_nodes() - 1).head<3>().norm(), 1e-3);
  for (int k = 0; k < fin.num_nodes(); ++k) {
    const double pn = fin.x(I::kPn, k), pe = fin.x(I::kPe, k),
                 h = -fin.x(I::kPd, k);
    EXPECT_LE(std::abs(pe), -pn * std::tan(2.0 * M_PI / 180) + 1e-3) << k;
    EXPECT_LE(h, -pn * std::tan(5.0 * M_PI / 180) + 1e-3) << k;
    EXPECT_GE(h, -pn * std::tan(3.0 * M_PI / 180) - 1e-3) << k;
  }
  EXPECT_NEAR(r.switch_time_s, fin.t[0], 1e-12);
  EXPECT_GT(fin.duration(), 20.0);
  // The objective recomputed independently from the trajectory (46)-(48).
  double J = 0.02 * (r.ptr.trajectory.phases[0].duration() + fin.duration());
  for (int p = 0; p < 2; ++p) {
    const auto& pt = r.ptr.trajectory.phases[p];
    for (int k = p == 0 ? 0 : 1; k < pt.num_nodes(); ++k) {
      J += 10.0 * pt.u(I::kThrottleCmd, k) * pt.u(I::kThrottleCmd, k);
      J += 10.0 * pt.x.col(k).segment(I::kP, 3).squaredNorm();
    }
    for (int k = 0; k + 1 < pt.num_nodes(); ++k) {
      J += (pt.u.col(k + 1).head(3) - pt.u.col(k).head(3)).squaredNorm();
    }
  }
  EXPECT_NEAR(J, r.ptr.objective, 1e-9);
}

class SmallLanding : public ::testing::Test {
 protected:
  RunwayLandingSpec Small() {
    RunwayLandingSpec s = Scenario("B");
    s.base_segments = 10;
    s.final_segments = 5;
    return s;
  }
};

TEST_F(SmallLanding, VirtualControlAndTrustRegionDriveTermination) {
  const RunwayLandingSpec spec = Small();
  const RunwayLandingResult r = SolveRunwayLanding(spec);
  ASSERT_EQ(r.ptr.status, scp::Status::kConverged) << r.ptr.message;
  ASSERT_GE(r.ptr.history.size(), 3u);
  // The straight-line guess is not dynamically feasible: the first
  // subproblem needs virtual control, and the reference's flow defect shrinks.
  EXPECT_GT(r.ptr.history.front().virtual_control, 1e-4);
  EXPECT_GT(r.ptr.history.front().reference_defect, 1e-2);
  const scp::PtrIteration& last = r.ptr.history.back();
  EXPECT_LT(last.virtual_control, spec.ptr.tolerance_virtual_control);
  EXPECT_LT(last.trust_region, spec.ptr.tolerance_trust_region);
  EXPECT_LT(r.ptr.max_defect, 1e-3);
  for (size_t i = 0; i + 1 < r.ptr.history.size(); ++i) {
    const auto& h = r.ptr.history[i];
    EXPECT_FALSE(h.virtual_control < spec.ptr.tolerance_virtual_control &&
                 h.trust_region < spec.ptr.tolerance_trust_region)
        << "should have stopped at iteration " << h.iteration;
    EXPECT_NEAR(h.total,
                h.objective + h.virtual_control_weight * h.virtual_control +
                    h.trust_region_weight * h.trust_region,
                1e-9);
  }
}

TEST_F(SmallLanding, IterationLimitAndInvalidOptions) {
  RunwayLandingSpec spec = Small();
  spec.ptr.max_iterations = 3;
  const RunwayLandingResult r = SolveRunwayLanding(spec);
  EXPECT_EQ(r.ptr.status, scp::Status::kMaxIterations);
  EXPECT_EQ(r.ptr.history.size(), 3u);
  spec.ptr.extrapolation = 0.5;
  const RunwayLandingResult bad = SolveRunwayLanding(spec);
  EXPECT_EQ(bad.ptr.status, scp::Status::kInvalidInput);
  EXPECT_NE(bad.ptr.message.find("extrapolation"), std::string::npos);
}

// (50): after one iteration from the same reference, the gamma step is
// gamma times the plain one.
TEST_F(SmallLanding, ExtrapolationStepIsGammaTimesTheSubproblemStep) {
  RunwayLandingSpec spec = Small();
  spec.ptr.max_iterations = 1;
  const RunwayLandingProblem b = BuildRunwayLanding(spec);
  scp::PtrOptions o1 = b.options;
  o1.UsePaperRules();  // every step taken, as (50) is written
  scp::PtrOptions o2 = o1;
  o2.extrapolation = 1.5;
  const scp::PtrResult r1 = scp::SolvePtr(b.problem, b.mesh, b.z0, o1);
  const scp::PtrResult r2 = scp::SolvePtr(b.problem, b.mesh, b.z0, o2);
  ASSERT_EQ(r1.history.size(), 1u);
  ASSERT_EQ(r2.history.size(), 1u);
  const Eigen::VectorXd d1 = r1.z - b.z0, d2 = r2.z - b.z0;
  EXPECT_GT(d1.norm(), 0.0);
  EXPECT_LT((d2 - 1.5 * d1).cwiseAbs().maxCoeff(),
            1e-9 * (1.0 + d1.cwiseAbs().maxCoeff()));
}

TEST_F(SmallLanding, ExtrapolatedRunConverges) {
  RunwayLandingSpec spec = Small();
  spec.ptr.extrapolation = 1.2;
  const RunwayLandingResult r = SolveRunwayLanding(spec);
  ASSERT_EQ(r.ptr.status, scp::Status::kConverged) << r.ptr.message;
  EXPECT_TRUE(r.certificate.passed) << r.certificate.message;
}

// Without alignment the landing is cheaper (fewer constraints); the
// state-triggered form also aligns the nodes below h_c. The paper runs B's
// STC case with other weights than Table 2's; here w_tr is doubled, as
// Algorithm 2 would after a first attempt that hit I_max.
TEST(RunwayLanding, AlignmentFormulationsOnScenarioB) {
  RunwayLandingSpec none = Scenario("B"), stc = Scenario("B"),
                    two = Scenario("B");
  none.alignment = AlignmentMode::kNone;
  stc.alignment = AlignmentMode::kStateTriggered;
  stc.ptr.trust_region_weight = 2.0;
  const RunwayLandingResult rn = SolveRunwayLanding(none);
  const RunwayLandingResult rs = SolveRunwayLanding(stc);
  const RunwayLandingResult rt = SolveRunwayLanding(two);
  ASSERT_EQ(rn.ptr.status, scp::Status::kConverged) << rn.ptr.message;
  ASSERT_EQ(rs.ptr.status, scp::Status::kConverged) << rs.ptr.message;
  ASSERT_EQ(rt.ptr.status, scp::Status::kConverged) << rt.ptr.message;
  EXPECT_LT(rn.ptr.objective, rt.ptr.objective);
  EXPECT_LT(rn.ptr.objective, rs.ptr.objective);
  const ocp::PhaseTrajectory& pt = rs.ptr.trajectory.phases[0];
  for (int k = 0; k < pt.num_nodes(); ++k) {
    const double h = -pt.x(I::kPd, k), pn = pt.x(I::kPn, k);
    if (h < 499.0) {
      EXPECT_LE(std::abs(pt.x(I::kPe, k)),
                -pn * std::tan(2.0 * M_PI / 180) + 1e-2)
          << k;
    }
  }
  EXPECT_TRUE(rt.certificate.passed) << rt.certificate.message;
  EXPECT_TRUE(rs.certificate.passed) << rs.certificate.message;
}

bool BelowTriggerNodesInsideCone(const ocp::PhaseTrajectory& pt, double tol) {
  bool ok = true;
  for (int k = 0; k < pt.num_nodes(); ++k) {
    const double h = -pt.x(I::kPd, k), pn = pt.x(I::kPn, k);
    if (h >= 500.0) continue;
    const double d = -pn;
    ok =
        ok && std::abs(pt.x(I::kPe, k)) <= d * std::tan(2.0 * M_PI / 180) + tol;
    ok = ok && h <= d * std::tan(5.0 * M_PI / 180) + tol;
    ok = ok && h >= d * std::tan(3.0 * M_PI / 180) - tol;
  }
  return ok;
}

// Scenario C with the state-triggered alignment: the published
// linearisation (36) cycles between two iterates (the cone is "satisfied"
// in the linearisation by climbing back above h_c, and the next reference,
// above h_c, drops the constraint); imposing the cone itself below h_c
// converges, every node below h_c inside the cone.
TEST(RunwayLanding, StateTriggeredAlignmentConvergesOnScenarioC) {
  RunwayLandingSpec cone = Scenario("C");
  cone.alignment = AlignmentMode::kStateTriggered;
  const RunwayLandingResult rc = SolveRunwayLanding(cone);
  ASSERT_EQ(rc.ptr.status, scp::Status::kConverged) << rc.ptr.message;
  EXPECT_TRUE(rc.certificate.passed) << rc.certificate.message;
  EXPECT_TRUE(BelowTriggerNodesInsideCone(rc.ptr.trajectory.phases[0], 1e-2));
  // Within 6 % of the paper's Table 3 STC cost for C (10.9931), below it.
  EXPECT_NEAR(rc.ptr.objective, 10.9931, 0.06 * 10.9931);
  RunwayLandingSpec paper = cone;
  paper.stc_trigger_gradient = true;
  paper.rules = PtrRules::kPaper;
  paper.ptr.max_iterations = 60;
  const RunwayLandingResult rp = SolveRunwayLanding(paper);
  EXPECT_EQ(rp.ptr.status, scp::Status::kMaxIterations);
  // The cycle: the objective of the last iterations alternates.
  ASSERT_GE(rp.ptr.history.size(), 4u);
  const auto& h = rp.ptr.history;
  const size_t n = h.size();
  EXPECT_NEAR(h[n - 1].objective, h[n - 3].objective, 1e-2);
  EXPECT_GT(std::abs(h[n - 1].objective - h[n - 2].objective), 0.1);
  // The robust rules (acceptance test on the true merit) leave the cycle.
  paper.rules = PtrRules::kRobust;
  paper.ptr.max_iterations = 100;
  const RunwayLandingResult rr = SolveRunwayLanding(paper);
  EXPECT_EQ(rr.ptr.status, scp::Status::kConverged) << rr.ptr.message;
  EXPECT_TRUE(rr.certificate.passed) << rr.certificate.message;
}

// Beyond the paper. Monte Carlo case 215 (around C, seed 1): the paper's
// rules shorten the base leg, fly it by virtual control and settle with
// J_tr -> 0 but J_vc ~ 4 until I_max; the robust rules (bounded duration
// step, acceptance test, growing w_vc) converge, certified, and the default
// rules fall back to them.
TEST(RunwayLanding, RobustRulesConvergeWherePaperRulesStall) {
  const std::vector<StudyCase> cases = MonteCarloCases(100, 1);
  ASSERT_EQ(cases[215].index, 215);
  RunwayLandingSpec spec = cases[215].spec;
  ASSERT_EQ(TouchdownInfeasibility(spec), "");
  spec.rules = PtrRules::kPaper;
  const RunwayLandingResult paper = SolveRunwayLanding(spec);
  EXPECT_EQ(paper.ptr.status, scp::Status::kMaxIterations);
  EXPECT_GT(paper.ptr.virtual_control, 1e-4);
  EXPECT_LT(paper.ptr.trust_region, 1e-4);
  EXPECT_EQ(paper.runs, 1);
  for (const auto& h : paper.ptr.history) {
    EXPECT_EQ(h.virtual_control_weight, 1e2);
    EXPECT_TRUE(h.accepted);
  }

  spec.rules = PtrRules::kRobust;
  const RunwayLandingResult robust = SolveRunwayLanding(spec);
  ASSERT_EQ(robust.ptr.status, scp::Status::kConverged) << robust.ptr.message;
  EXPECT_TRUE(robust.certificate.passed) << robust.certificate.message;
  EXPECT_LT(robust.ptr.iterations, 60);
  // The rules acted: some step was judged and the weights moved.
  bool judged = false, moved = false;
  for (const auto& h : robust.ptr.history) {
    judged = judged || h.merit_ratio != 1.0;
    moved = moved || h.trust_region_weight != 1.0 ||
            h.virtual_control_weight != 1e2;
    EXPECT_GE(h.trust_region_weight, 1.0);
    EXPECT_GE(h.virtual_control_weight, 1e2);
  }
  EXPECT_TRUE(judged);
  EXPECT_TRUE(moved);

  spec.rules = PtrRules::kPaperThenRobust;
  const RunwayLandingResult both = SolveRunwayLanding(spec);
  EXPECT_EQ(both.runs, 2);
  EXPECT_EQ(both.rules_used, PtrRules::kRobust);
  EXPECT_EQ(both.ptr.status, scp::Status::kConverged);
  // Its paper-rules run stopped at the stall, well before I_max.
  EXPECT_GE(both.total_iterations, robust.ptr.iterations + 2);
  EXPECT_LT(both.total_iterations,
            robust.ptr.iterations + spec.paper_attempt_iterations);
  EXPECT_NEAR(both.ptr.objective, robust.ptr.objective, 1e-9);
}

// The duration of a phase moves by at most the step ratio per iteration
// (robust rules); the paper's first step from the straight-line guess is
// not bounded so.
TEST_F(SmallLanding, DurationStepIsBoundedPerIteration) {
  RunwayLandingSpec spec = Small();
  spec.rules = PtrRules::kRobust;
  spec.ptr.max_iterations = 1;
  spec.ptr.acceptance_test = false;  // keep the first step
  const RunwayLandingProblem b = BuildRunwayLanding(spec);
  const scp::PtrResult r = scp::SolvePtr(b.problem, b.mesh, b.z0, b.options);
  ASSERT_EQ(r.history.size(), 1u);
  const transcription::VariableLayout lay(b.problem, b.mesh);
  for (int p = 0; p < lay.num_phases(); ++p) {
    const double s0 = b.z0[lay.duration(p)], s1 = r.z[lay.duration(p)];
    EXPECT_LE(s1, 2.0 * s0 * (1 + 1e-6)) << p;
    EXPECT_GE(s1, 0.5 * s0 * (1 - 1e-6)) << p;
  }
  scp::PtrOptions bad = b.options;
  bad.duration_step_ratio = 0.5;
  EXPECT_NE(bad.Validate(13, 4).find("duration_step_ratio"), std::string::npos);
  bad = b.options;
  bad.virtual_control_growth = 0.5;
  EXPECT_NE(bad.Validate(13, 4).find("virtual_control_growth"),
            std::string::npos);
  bad = b.options;
  bad.acceptance_ratio_good = 0.9;
  EXPECT_NE(bad.Validate(13, 4).find("acceptance_ratio_good"),
            std::string::npos);
}

// Section IV.B: node-wise roll limits let the roll exceed 15 deg between
// nodes from the initial condition (54); the integral constraints (40)-(43)
// keep it far closer to the limit.
TEST(RunwayLanding, ContinuousTimeConstraintReducesInterSampleRoll) {
  RunwayLandingSpec with = Scenario("ct"), without = Scenario("ct");
  without.continuous_time = false;
  const RunwayLandingResult rw = SolveRunwayLanding(with);
  const RunwayLandingResult ro = SolveRunwayLanding(without);
  ASSERT_EQ(rw.ptr.status, scp::Status::kConverged) << rw.ptr.message;
  ASSERT_EQ(ro.ptr.status, scp::Status::kConverged) << ro.ptr.message;
  EXPECT_LT(rw.certificate.max_roll_excess_nodes_rad, 1e-6);
  EXPECT_LT(ro.certificate.max_roll_excess_nodes_rad, 1e-6);
  EXPECT_GT(ro.certificate.max_roll_excess_rad,
            5.0 * rw.certificate.max_roll_excess_rad);
}

// With phi = theta = 0 at touchdown the ground's vertical speed there is
// w + wind_D, so an updraft above v_final[2] leaves only touchdowns reached
// from below the runway. SolveRunwayLanding says so without solving; xPTR
// run anyway on the node-wise problem (altitude >= 0 at the nodes only)
// returns exactly such a plan, and the certificate's dense altitude check
// catches it. Below the limit the same scenario lands, certified, above
// ground.
TEST(RunwayLanding, UpdraftAboveTheTouchdownSinkLimitHasNoTouchdown) {
  RunwayLandingSpec spec = Scenario("A");
  spec.wind_ned_mps = Eigen::Vector3d(0.0, 0.0, -3.5);
  const std::string why = TouchdownInfeasibility(spec);
  EXPECT_NE(why.find("wind_ned_mps[2]"), std::string::npos) << why;
  EXPECT_NE(why.find("v_final[2]"), std::string::npos) << why;
  const RunwayLandingResult none = SolveRunwayLanding(spec);
  EXPECT_EQ(none.ptr.status, scp::Status::kInfeasible);
  EXPECT_EQ(none.runs, 0);
  EXPECT_EQ(none.ptr.message, why);

  const RunwayLandingProblem b = BuildRunwayLanding(spec);
  const scp::PtrResult r = scp::SolvePtr(b.problem, b.mesh, b.z0, b.options);
  ASSERT_TRUE(scp::HasIterate(r.status)) << r.message;
  const verify::RunwayCertificate c = verify::VerifyRunwayLanding(
      b.problem, r.trajectory, RunwayChecksFor(spec),
      RunwayCertificateOptionsFor(spec));
  // Every node is at or above the runway's plane; the flight is not.
  for (const auto& pt : r.trajectory.phases) {
    for (int k = 0; k < pt.num_nodes(); ++k)
      EXPECT_LE(pt.x(I::kPd, k), 1e-6) << k;
  }
  EXPECT_GT(c.max_below_ground_m, 0.1) << r.message;
  EXPECT_FALSE(c.passed);
  EXPECT_NE(c.message.find("below the runway"), std::string::npos) << c.message;

  spec.wind_ned_mps = Eigen::Vector3d(0.0, 0.0, -2.5);
  EXPECT_EQ(TouchdownInfeasibility(spec), "");
  const RunwayLandingResult ok = SolveRunwayLanding(spec);
  ASSERT_EQ(ok.ptr.status, scp::Status::kConverged) << ok.ptr.message;
  EXPECT_TRUE(ok.certificate.passed) << ok.certificate.message;
  EXPECT_LE(ok.certificate.max_below_ground_m, 0.1);
}

}  // namespace
}  // namespace vertiplan::missions
