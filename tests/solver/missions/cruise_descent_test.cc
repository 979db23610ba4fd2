#include "solver/missions/cruise_descent.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "solver/missions/cruise_descent_solve.h"
#include "solver/transcription/first_order_hold.h"

namespace vertiplan::missions {
namespace {

CruiseDescentSpec Spec(int scenario, Convexification c) {
  CruiseDescentSpec s = scenario == 1 ? CruiseDescentSpec::Scenario1()
                                      : CruiseDescentSpec::Scenario2();
  s.convexification = c;
  return s;
}

TEST(CruiseDescentSpec, ValidateNamesTheField) {
  CruiseDescentSpec s;
  EXPECT_EQ(s.Validate(), "");
  s.rta_s = 100.0;  // 20.5 km in 100 s is above v_max
  EXPECT_NE(s.Validate().find("rta_s"), std::string::npos);
  s = {};
  s.thrust_max_n = 2000.0;  // cannot hover
  EXPECT_NE(s.Validate().find("thrust_max_n"), std::string::npos);
  s = {};
  s.vehicle.mass_kg = 0.0;
  EXPECT_NE(s.Validate().find("vehicle.mass_kg"), std::string::npos);
}

TEST(CruiseDescent, BuildsTheTwoPhaseProblemOfThePaper) {
  for (auto c : {Convexification::kRelaxed, Convexification::kQuadratic}) {
    const CruiseDescentSetup s = BuildCruiseDescent(Spec(2, c));
    ASSERT_EQ(s.problem.Validate(), "");
    ASSERT_EQ(s.guess.Validate(s.problem), "");
    EXPECT_EQ(s.problem.num_phases(), 2);
    EXPECT_EQ(s.mesh.num_nodes(0), 51);
    EXPECT_EQ(s.mesh.num_nodes(1), 71);
    EXPECT_EQ(s.problem.phases[0].num_controls(),
              c == Convexification::kRelaxed ? 3 : 2);
    // The guess meets the boundary conditions and the arrival time.
    EXPECT_NEAR(s.guess.phases[1].end_time(), 1500.0, 1e-9);
    EXPECT_NEAR(s.guess.phases[0].x(0, 50), 10000.0, 1e-6);
    EXPECT_NEAR(s.guess.phases[1].x(1, 70), 0.0, 1e-6);
    EXPECT_NEAR(s.guess.phases[0].x(2, 0), 13.83, 1e-12);
  }
}

// Regression of both scenarios, both convexifications, robust mode: the
// objective (J = int 1/2 T^2 dt) and the iteration counts, with passing
// certificates (re-integration) and a lossless relaxation.
struct Reference {
  int scenario;
  Convexification conv;
  double cost;
  int iterations;
};

class RobustRegression : public ::testing::TestWithParam<Reference> {};

TEST_P(RobustRegression, ConvergesCertifiedWithTheReferenceObjective) {
  const Reference ref = GetParam();
  const CruiseDescentOutcome out =
      SolveCruiseDescent(Spec(ref.scenario, ref.conv), {});
  ASSERT_EQ(out.scp.status, scp::Status::kConverged) << out.scp.message;
  EXPECT_EQ(out.transcription, TranscriptionKind::kFirstOrderHold);
  EXPECT_NEAR(out.scp.cost / ref.cost, 1.0, 2e-6);
  EXPECT_NEAR(out.scp.iterations, ref.iterations, 4);
  EXPECT_TRUE(out.certified) << out.certificate.message;
  EXPECT_LT(out.terminal_position_error_m, 1.0);
  EXPECT_LT(out.terminal_velocity_error_mps, 0.1);
  EXPECT_LE(out.certificate.max_bound_violation_rel, 1e-6);
  EXPECT_TRUE(out.relaxation_lossless) << out.relaxation_gap;
  // Convergence is judged on a subproblem solved to the conic tolerances,
  // not on an inexact one.
  EXPECT_EQ(out.scp.history.back().subproblem_tolerance, 0.0);
  EXPECT_EQ(out.scp.history.back().subproblem_status, conic::Status::kSolved);
  // The trapezoidal integral of T^2 is twice the cost for Problem 5, and
  // equal to it up to the relaxation gap for Problem 4.
  EXPECT_NEAR(out.thrust_squared_integral / (2.0 * out.scp.cost), 1.0, 1e-6);
}

// The robust SCP drops the control bounds the cones imply, and only those:
// the upper bound on u3 (Problem 4) stays, and the solved plan meets every
// bound of the full problem at its nodes.
TEST(CruiseDescent, OnlyImpliedControlBoundsAreDropped) {
  for (auto c : {Convexification::kQuadratic, Convexification::kRelaxed}) {
    const bool relaxed = c == Convexification::kRelaxed;
    const CruiseDescentSpec spec = Spec(1, c);
    const CruiseDescentSetup s = BuildCruiseDescent(spec);
    const ocp::MultiPhaseProblem p =
        WithoutImpliedControlBounds(s.problem, relaxed);
    ASSERT_EQ(p.Validate(), "");
    for (const ocp::Phase& ph : p.phases) {
      EXPECT_FALSE(ph.control_lower.head(2).allFinite());
      EXPECT_FALSE(ph.control_upper.head(2).allFinite());
      if (relaxed) {
        EXPECT_FALSE(std::isfinite(ph.control_lower[2]));
        EXPECT_EQ(ph.control_upper[2], spec.thrust_max_n * spec.thrust_max_n);
      }
      EXPECT_EQ(ph.soc_constraints.size(), 2u);
      EXPECT_EQ(ph.linear_constraints.size(), 1u);
    }
    const CruiseDescentOutcome out = SolveCruiseDescent(spec, {});
    ASSERT_EQ(out.scp.status, scp::Status::kConverged) << out.scp.message;
    for (int q = 0; q < 2; ++q) {
      const ocp::Phase& ph = s.problem.phases[q];
      const Eigen::MatrixXd& u = out.scp.trajectory.phases[q].u;
      for (int k = 0; k < u.cols(); ++k) {
        for (int j = 0; j < u.rows(); ++j) {
          const double tol =
              1e-7 * spec.thrust_max_n * (j == 2 ? spec.thrust_max_n : 1.0);
          EXPECT_GE(u(j, k), ph.control_lower[j] - tol);
          EXPECT_LE(u(j, k), ph.control_upper[j] + tol);
        }
      }
    }
  }
}

// Slacks on demand (the default) against slacks from the first subproblem
// on: the same problem solved two ways lands at the same plan (the valley
// along the transition time is flat, so the objectives agree to 1e-5, not
// to the last digit), and the feasible mission never needs virtual control.
TEST(CruiseDescent, SlacksOnDemandAgreeWithSlacksThroughout) {
  for (auto c : {Convexification::kQuadratic, Convexification::kRelaxed}) {
    const CruiseDescentSetup s = BuildCruiseDescent(Spec(1, c));
    scp::Options o;
    o.trust_region_state = s.trust_region_state;
    o.trust_region_duration = s.trust_region_duration;
    o.tolerance_state = s.tolerance_state;
    o.tolerance_duration = s.tolerance_duration;
    transcription::FirstOrderHold tr(s.problem, s.mesh);
    const scp::Result lazy = scp::Solve(tr, tr.FromTrajectory(s.guess), o);
    scp::Options eager = o;
    eager.virtual_control_on_demand = false;
    eager.path_slack_on_demand = false;
    const scp::Result full = scp::Solve(tr, tr.FromTrajectory(s.guess), eager);
    ASSERT_EQ(lazy.status, scp::Status::kConverged) << lazy.message;
    ASSERT_EQ(full.status, scp::Status::kConverged) << full.message;
    EXPECT_NEAR(lazy.cost / full.cost, 1.0, 1e-5);
    EXPECT_LT(lazy.max_defect, 1e-8);
    for (const scp::IterationRecord& h : lazy.history) {
      EXPECT_FALSE(h.soft_defects) << "iteration " << h.iteration;
    }
    EXPECT_FALSE(lazy.history.front().soft_path_rows);
    for (const scp::IterationRecord& h : full.history) {
      EXPECT_TRUE(h.soft_defects && h.soft_path_rows);
    }
    // The transition time, where the valley is flat, to 0.1 s.
    EXPECT_NEAR(lazy.trajectory.phases[0].duration(),
                full.trajectory.phases[0].duration(), 0.1);
  }
}

// Scenario 1 took 16 iterations before the rejection-shrink model and the
// slacks on demand (docs/scp.md, "Benchmark"), then 11 (Problem 5) and 12
// (Problem 4) to 4.217223716e9 / 4.217223326e9 with endgame_defect = 1e-5
// and endgame_safety = 0.25. With 2e-5 and 0.15 its endgame starts after the
// sixth step (defect 1.7e-5) and it stops 2.0e-5 (relative) higher, 7
// iterations in: the valley along the
// transition time is flat, and where the loop stops in it depends on the
// radius history (its floor, reached by 50 iterations at the full radius
// without endgame, is about 4.21674e9: 1.2e-4 below the old stopping point,
// 1.4e-4 below the new one). Scenario 2 is unchanged by it. The inexact early
// subproblems (Options::inexact_defect_fraction) left these objectives
// within 1e-7 and took one iteration off scenario 2, Problem 4 (16 -> 15).
INSTANTIATE_TEST_SUITE_P(
    BothScenarios, RobustRegression,
    ::testing::Values(
        Reference{1, Convexification::kQuadratic, 4.217309300e9, 7},
        Reference{1, Convexification::kRelaxed, 4.217309194e9, 7},
        Reference{2, Convexification::kQuadratic, 4.198321728e9, 16},
        Reference{2, Convexification::kRelaxed, 4.198322056e9, 15}));

// The robust SCP's options as SolveCruiseDescent() sets them.
scp::Options RobustOptions(const CruiseDescentSetup& s) {
  scp::Options o;
  o.trust_region_state = s.trust_region_state;
  o.trust_region_duration = s.trust_region_duration;
  o.tolerance_state = s.tolerance_state;
  o.tolerance_duration = s.tolerance_duration;
  return o;
}

int InteriorPointIterations(const scp::Result& r) {
  int n = 0;
  for (const scp::IterationRecord& h : r.history) n += h.subproblem_iterations;
  return n;
}

// Endgame (Options::endgame_defect): after an accepted step whose defect is
// at most endgame_defect, the radius is capped so that the next step's
// second-order defect is within the tolerance. Scenario 1's sixth step
// leaves a defect of 1.7e-5: with the default 2e-5 (safety 0.15) the next
// radius is about 1e-2 of the last one and that step converges; with the
// old 1e-5 (and 0.25) the loop went on at twice the radius into a rejected
// step (a bulge over z_max) and polished at tiny radii (11 iterations).
TEST(CruiseDescent, EndgameStartsAfterTheSixthStepOfScenario1) {
  const CruiseDescentSetup s =
      BuildCruiseDescent(Spec(1, Convexification::kQuadratic));
  const ocp::MultiPhaseProblem p =
      WithoutImpliedControlBounds(s.problem, false);
  transcription::FirstOrderHold tr(p, s.mesh);
  scp::Options o = RobustOptions(s);
  ASSERT_EQ(o.endgame_defect, 2e-5);
  ASSERT_EQ(o.endgame_safety, 0.15);
  const scp::Result r = scp::Solve(tr, tr.FromTrajectory(s.guess), o);
  // The old threshold, through the mission's engine-options hook.
  CruiseDescentSolveOptions old;
  old.adjust_engine = [](scp::Options* e) {
    e->endgame_defect = 1e-5;
    e->endgame_safety = 0.25;
  };
  const scp::Result r1 =
      SolveCruiseDescent(Spec(1, Convexification::kQuadratic), old).scp;
  ASSERT_EQ(r.status, scp::Status::kConverged) << r.message;
  ASSERT_EQ(r1.status, scp::Status::kConverged) << r1.message;
  ASSERT_GE(r.history.size(), 7u);
  const scp::IterationRecord& sixth = r.history[5];
  EXPECT_TRUE(sixth.accepted);
  EXPECT_GT(sixth.max_dynamics_defect, 1e-5);
  EXPECT_LE(sixth.max_defect, 2e-5);
  // The cap: r sqrt(0.25 tolerance / defect).
  EXPECT_NEAR(
      r.history[6].radius_factor,
      sixth.radius_factor * std::sqrt(o.endgame_safety * o.defect_tolerance /
                                      sixth.max_dynamics_defect),
      1e-12);
  for (const scp::IterationRecord& h : r.history) {
    EXPECT_TRUE(h.accepted) << "iteration " << h.iteration;
  }
  EXPECT_EQ(r.iterations, 7);
  EXPECT_EQ(r1.iterations, 11);
  EXPECT_LT(r.max_defect, o.defect_tolerance);
  EXPECT_NEAR(r.cost / r1.cost, 1.0, 5e-5);
}

// A stopping tolerance (65) of 1 mm, 1 mm/s and 1 ms is below what the
// smallest trust region (min_radius_factor) lets a step show: the loop ends
// at a reference within the defect tolerance where every step's ratio is
// noise (the model predicts the removal of residual defects below the
// tolerance, every step leaves as much). The flatness test then looks at
// the cost part of the prediction, and the run converges instead of
// shrinking its trust region away (trust_region_collapsed before).
TEST(CruiseDescent, TightStoppingToleranceConvergesOnTheFlatModel) {
  for (int scenario : {1, 2}) {
    CruiseDescentSolveOptions o;
    o.tolerance = 1e-3;
    const CruiseDescentOutcome out =
        SolveCruiseDescent(Spec(scenario, Convexification::kRelaxed), o);
    ASSERT_EQ(out.scp.status, scp::Status::kConverged)
        << "scenario " << scenario << ": " << out.scp.message;
    EXPECT_TRUE(out.certified) << out.certificate.message;
    EXPECT_LT(out.scp.max_defect, 1e-8);
    EXPECT_LE(out.scp.iterations, 20);
    // The last step did not meet the 1 mm test on its own: the flat model
    // stopped the run.
    const scp::IterationRecord& last = out.scp.history.back();
    const bool within = last.step_state.maxCoeff() <= 1e-3 &&
                        last.step_duration.maxCoeff() <= 1e-3;
    EXPECT_FALSE(last.accepted && within) << "scenario " << scenario;
  }
}

// Scenario 2's hard subproblem at iteration 13 is nearly infeasible (its
// primal residual stalls at 3.7e-8): given up as soon as its interior-point
// iterates show it, the run takes the same path as when the solve runs to
// its 40-iteration limit (the same forms, steps and objective), with fewer
// interior-point iterations.
TEST(CruiseDescent, NearlyInfeasibleHardFormIsGivenUpOnTheSamePath) {
  const CruiseDescentSetup s =
      BuildCruiseDescent(Spec(2, Convexification::kQuadratic));
  // The transcription keeps a reference to the problem.
  const ocp::MultiPhaseProblem p =
      WithoutImpliedControlBounds(s.problem, false);
  transcription::FirstOrderHold tr(p, s.mesh);
  scp::Options o = RobustOptions(s);
  o.inexact_defect_fraction = 0.0;  // this test is about the form switch
  const scp::Result early = scp::Solve(tr, tr.FromTrajectory(s.guess), o);
  o.nearly_infeasible_min_iterations = 0;
  const scp::Result late = scp::Solve(tr, tr.FromTrajectory(s.guess), o);
  ASSERT_EQ(early.status, scp::Status::kConverged) << early.message;
  ASSERT_EQ(late.status, scp::Status::kConverged) << late.message;
  ASSERT_EQ(early.history.size(), late.history.size());
  int abandoned = 0;
  for (size_t k = 0; k < early.history.size(); ++k) {
    const scp::IterationRecord& a = early.history[k];
    const scp::IterationRecord& b = late.history[k];
    EXPECT_EQ(a.accepted, b.accepted) << "iteration " << a.iteration;
    EXPECT_EQ(a.soft_path_rows, b.soft_path_rows)
        << "iteration " << a.iteration;
    EXPECT_FALSE(b.subproblem_abandoned);
    if (a.subproblem_abandoned) {
      ++abandoned;
      EXPECT_FALSE(a.soft_path_rows);
      EXPECT_EQ(a.subproblem_status, conic::Status::kUnsolved);
      EXPECT_NE(b.subproblem_status, conic::Status::kSolved);
      EXPECT_LT(a.subproblem_iterations, b.subproblem_iterations);
    } else {
      EXPECT_EQ(a.subproblem_iterations, b.subproblem_iterations);
    }
  }
  EXPECT_EQ(abandoned, 1);
  EXPECT_NEAR(early.cost / late.cost, 1.0, 1e-12);
  EXPECT_LT(InteriorPointIterations(early), InteriorPointIterations(late));
}

// Inexact subproblems: only while the reference is far from feasible, at
// min(1e-6, 1e-3 x its max scaled defect); the run converges on a subproblem
// solved in full, to the objective of the loop that solves every subproblem
// in full (within 2e-6; measured 9e-8), with fewer interior-point
// iterations.
// Warm-started subproblems (scp::Options::warm_start_weight, on by default):
// the same SCP iterations and end point as cold starts, with fewer
// interior-point iterations, on both scenarios.
TEST(CruiseDescent, WarmStartedSubproblemsTakeFewerInteriorPointIterations) {
  for (int scenario : {1, 2}) {
    const CruiseDescentSetup s =
        BuildCruiseDescent(Spec(scenario, Convexification::kQuadratic));
    const ocp::MultiPhaseProblem p =
        WithoutImpliedControlBounds(s.problem, false);
    transcription::FirstOrderHold tr(p, s.mesh);
    scp::Options warm = RobustOptions(s);
    ASSERT_GT(warm.warm_start_weight, 0.0);
    scp::Options cold = warm;
    cold.warm_start_weight = 0.0;
    const scp::Result rw = scp::Solve(tr, tr.FromTrajectory(s.guess), warm);
    const scp::Result rc = scp::Solve(tr, tr.FromTrajectory(s.guess), cold);
    ASSERT_EQ(rw.status, scp::Status::kConverged) << rw.message;
    ASSERT_EQ(rc.status, scp::Status::kConverged) << rc.message;
    EXPECT_EQ(rw.iterations, rc.iterations) << "scenario " << scenario;
    EXPECT_LT(InteriorPointIterations(rw), 0.9 * InteriorPointIterations(rc))
        << "scenario " << scenario;
    EXPECT_NEAR(rw.cost / rc.cost, 1.0, 1e-7);
    EXPECT_LT(rw.max_defect, warm.defect_tolerance);
    scp::Options bad = warm;
    bad.warm_start_weight = 1.0;
    EXPECT_NE(bad.Validate(2).find("warm_start_weight"), std::string::npos)
        << bad.Validate(2);
  }
}

TEST(CruiseDescent, InexactSubproblemsEarlyOnlyAndConvergedOnAnExactOne) {
  const CruiseDescentSetup s =
      BuildCruiseDescent(Spec(1, Convexification::kQuadratic));
  // The transcription keeps a reference to the problem.
  const ocp::MultiPhaseProblem p =
      WithoutImpliedControlBounds(s.problem, false);
  transcription::FirstOrderHold tr(p, s.mesh);
  scp::Options o = RobustOptions(s);
  const scp::Result r = scp::Solve(tr, tr.FromTrajectory(s.guess), o);
  scp::Options exact = o;
  exact.inexact_defect_fraction = 0.0;
  const scp::Result r0 = scp::Solve(tr, tr.FromTrajectory(s.guess), exact);
  ASSERT_EQ(r.status, scp::Status::kConverged) << r.message;
  ASSERT_EQ(r0.status, scp::Status::kConverged) << r0.message;
  int inexact = 0;
  double reference_defect = -1.0;  // the guess's is not in the history
  for (const scp::IterationRecord& h : r.history) {
    EXPECT_TRUE(conic::IsSolved(h.subproblem_status)) << h.iteration;
    if (h.subproblem_tolerance > 0.0) ++inexact;
    if (reference_defect >= 0.0) {
      const double expected =
          std::min(o.inexact_max_tolerance,
                   o.inexact_defect_fraction * reference_defect);
      if (expected > 1e-8) {
        // The loose test or the conic's own one, whichever came first.
        EXPECT_TRUE(h.subproblem_tolerance == expected ||
                    h.subproblem_tolerance == 0.0)
            << h.iteration;
      } else {
        EXPECT_EQ(h.subproblem_tolerance, 0.0) << h.iteration;
      }
    }
    if (h.accepted) reference_defect = h.max_defect;
  }
  // Iterations 1-4 are eligible; those where the conic solver's own test
  // fires first record 0 (2 or 3 of them, with the refinement policy).
  EXPECT_GE(inexact, 2);
  EXPECT_EQ(r.history.back().subproblem_tolerance, 0.0);
  EXPECT_EQ(r.history.back().subproblem_status, conic::Status::kSolved);
  EXPECT_LT(r.max_defect, o.defect_tolerance);
  EXPECT_NEAR(r.cost / r0.cost, 1.0, 2e-6);
  EXPECT_LT(InteriorPointIterations(r), InteriorPointIterations(r0));
  for (const scp::IterationRecord& h : r0.history) {
    EXPECT_EQ(h.subproblem_tolerance, 0.0);
  }
}

// A mission the vehicle cannot fly: 4 % lighter, so at the 6 deg pitch limit
// its sustainable cruise speed (sqrt(tan(6 deg) m g / (rho C_D S_x / 2)),
// 13.58 m/s) is below the mean cruise speed the 1500 s arrival needs (the
// nominal plan cruises 20 km in about 1457 s, 13.7 m/s). The robust
// mode says infeasible, with the residual defect as evidence, instead of a
// bare iteration limit.
TEST(CruiseDescent, UnflyableArrivalTimeIsReportedInfeasible) {
  CruiseDescentSpec spec = Spec(1, Convexification::kQuadratic);
  spec.initial_state[1] = spec.tod_z_m = spec.z_max_m = 525.0;
  spec.initial_state[2] *= 1.043;
  spec.vehicle.mass_kg *= 0.963;
  const double w = spec.vehicle.mass_kg * spec.vehicle.gravity_mps2;
  const double k = 0.5 * spec.vehicle.air_density_kgpm3 *
                   spec.vehicle.drag_coefficient * spec.vehicle.front_area_m2;
  const double v_cruise = std::sqrt(std::tan(6.0 * M_PI / 180.0) * w / k);
  EXPECT_LT(v_cruise, spec.tod_x_m / 1457.0);
  const CruiseDescentOutcome out = SolveCruiseDescent(spec, {});
  EXPECT_EQ(out.scp.status, scp::Status::kInfeasible) << out.scp.message;
  EXPECT_TRUE(scp::IsInfeasible(out.scp.status));
  // The linearisations without slacks fail, and the run goes on with the
  // virtual control that then carries the evidence.
  ASSERT_FALSE(out.scp.history.empty());
  EXPECT_FALSE(out.scp.history.front().soft_defects);
  EXPECT_TRUE(out.scp.history.back().soft_defects);
  EXPECT_NE(out.scp.message.find("virtual control"), std::string::npos);
  EXPECT_GT(out.scp.max_defect, 1e-4);
  // The last iterate comes back (the evidence), and it does not fly.
  ASSERT_TRUE(scp::HasIterate(out.scp.status));
  EXPECT_FALSE(out.certified);
  // The same request with the nominal mass converges and is certified.
  spec.vehicle.mass_kg /= 0.963;
  spec.initial_state[2] /= 1.043;
  const CruiseDescentOutcome ok = SolveCruiseDescent(spec, {});
  EXPECT_EQ(ok.scp.status, scp::Status::kConverged) << ok.scp.message;
  EXPECT_TRUE(ok.certified) << ok.certificate.message;
}

// The paper's method as published (fixed box, trapezoid, test (65)): dz
// stays pinned at delta_z = 5 m, (65) is never met, and the result says so
// instead of claiming convergence. Scenario 1 settles into a two-cycle;
// scenario 2 keeps wandering, and whether it is period two within 30
// iterations follows 1e-8-level differences in the subproblem solutions (the
// conic solver's refinement policy moved it), so only scenario 1 asserts the
// period.
class PaperTwoCycle : public ::testing::TestWithParam<int> {};

TEST_P(PaperTwoCycle, ReportsNonConvergenceTruthfully) {
  CruiseDescentSolveOptions o;
  o.mode = scp::Mode::kPaper;
  o.max_iterations = 30;
  const CruiseDescentOutcome out =
      SolveCruiseDescent(Spec(GetParam(), Convexification::kQuadratic), o);
  EXPECT_EQ(out.scp.status, scp::Status::kMaxIterations);
  EXPECT_EQ(out.transcription, TranscriptionKind::kTrapezoidal);
  const auto& h = out.scp.history;
  ASSERT_EQ(h.size(), 30u);
  const double j1 = h[28].cost, j2 = h[29].cost, j0 = h[27].cost;
  if (GetParam() == 1) {
    EXPECT_LT(std::abs(j2 - j0), 0.05 * std::abs(j2 - j1));  // period two
  }
  EXPECT_GT(std::abs(j2 - j1), 1e-6 * j2);
  for (size_t i = 20; i < h.size(); ++i) {
    EXPECT_NEAR(h[i].step_state[1], 5.0, 1e-5) << i;  // dz pinned at delta_z
    EXPECT_GT(h[i].trust_region_active_state[1], 0) << i;
  }
  // The trapezoidal plan does not fly as planned over 25 minutes.
  EXPECT_FALSE(out.certified);
}

INSTANTIATE_TEST_SUITE_P(BothScenarios, PaperTwoCycle, ::testing::Values(1, 2));

// Relaxation tightness: when u3 is forced above the thrust the dynamics need
// (Assumption 1 broken on purpose), u1^2 + u2^2 < u3 and the gap is seen.
TEST(CruiseDescent, RelaxationGapDetectsALossyRelaxation) {
  CruiseDescentSpec spec = Spec(2, Convexification::kRelaxed);
  spec.cruise_segments = 10;
  spec.descent_segments = 10;
  CruiseDescentSetup s = BuildCruiseDescent(spec);
  const double floor = 0.6 * spec.thrust_max_n;
  for (auto& ph : s.problem.phases) ph.control_lower[2] = floor * floor;
  transcription::FirstOrderHold tr(s.problem, s.mesh);
  scp::Options o;
  o.trust_region_state = s.trust_region_state;
  o.trust_region_duration = s.trust_region_duration;
  o.tolerance_state = s.tolerance_state;
  o.tolerance_duration = s.tolerance_duration;
  Eigen::VectorXd z0 = tr.FromTrajectory(s.guess);
  for (int p = 0; p < 2; ++p) {
    for (int k = 0; k < tr.layout().num_nodes(p); ++k) {
      z0[tr.layout().control(p, k) + 2] = floor * floor;
    }
  }
  const scp::Result r = scp::Solve(tr, z0, o);
  ASSERT_TRUE(scp::HasIterate(r.status)) << r.message;
  const double gap = RelaxationGap(r.trajectory, spec.thrust_max_n);
  const double weight = spec.vehicle.mass_kg * spec.vehicle.gravity_mps2;
  // Cruise near hover: gap about (floor^2 - (m g)^2) / Tmax^2.
  EXPECT_GT(gap, 0.5 * (floor * floor - weight * weight) /
                     (spec.thrust_max_n * spec.thrust_max_n));
  // Unforced, the same mesh gives a lossless relaxation.
  CruiseDescentSetup s2 = BuildCruiseDescent(spec);
  transcription::FirstOrderHold tr2(s2.problem, s2.mesh);
  const scp::Result r2 = scp::Solve(tr2, tr2.FromTrajectory(s2.guess), o);
  EXPECT_LT(RelaxationGap(r2.trajectory, spec.thrust_max_n), 1e-6);
}

}  // namespace
}  // namespace vertiplan::missions
