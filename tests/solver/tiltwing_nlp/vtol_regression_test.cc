// Regression of the VTOL take-off (certified, refined) and landing from
// their INDI-flown guesses; the landing on a coarse
// mesh (the divide and conquer of docs/tiltwing.md, differenced exact
// Hessian): the full problem converges, and its energy and phase times stay
// at the measured values. The energies are checked against P_el
// re-integrated along the flown states (the certificate's second
// quadrature). On these meshes the certificate's interval re-integration
// fails (the intervals are seconds long against the attitude dynamics);
// docs/tiltwing.md gives the refined, finer-mesh figures.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/missions/vtol_landing.h"
#include "solver/missions/vtol_takeoff.h"

namespace vertiplan::missions {
namespace {

void ExpectConvergedNear(const VtolResult& r, double energy_mj,
                         const std::vector<double>& durations_s) {
  ASSERT_TRUE(HasTrajectory(r.status)) << r.message;
  ASSERT_FALSE(r.stages.empty());
  const VtolStage& full = r.stages.back();
  EXPECT_EQ(full.name, "full");
  EXPECT_TRUE(nlp::IsSolved(full.status)) << nlp::ToString(full.status);
  ASSERT_EQ(r.phases.size(), durations_s.size());
  // Energy: 10 % band around the measured optimum of this mesh.
  EXPECT_NEAR(r.energy_j / 1e6, energy_mj, 0.1 * energy_mj);
  double flown = 0.0;
  for (size_t p = 0; p < r.phases.size(); ++p) {
    const VtolPhaseStats& s = r.phases[p];
    EXPECT_NEAR(s.duration_s(), durations_s[p], 0.15 * durations_s[p] + 0.5)
        << s.name;
    flown += s.energy_flown_j;
    EXPECT_GT(s.peak_power_w, s.average_power_w) << s.name;
  }
  // The NLP quadrature against the re-integrated flown states.
  EXPECT_NEAR(flown, r.energy_j, 0.1 * r.energy_j);
  // Well below the flown guess (the INDI flights are not optimal).
  EXPECT_LT(r.energy_j, 0.8 * r.guess_energy_j);
  // End conditions met on the plan.
  EXPECT_LT(r.certificate.max_end_violation, 1e-3) << r.certificate.worst_end;
}

TEST(VtolRegression, LandingFromTheFlownGuessOnEightIntervalsPerPhase) {
  VtolSolveOptions o;
  o.intervals = {8, 8};
  const VtolResult r = SolveVtolLanding(VtolLandingSpec{}, o);
  // Measured: 2.10 MJ (approach 0.53, landing 1.57) in 24.96 + 13.18 s. This
  // coarse mesh has several local optima (2.2-3.2 MJ were measured under
  // nearby Ipopt settings); which one is reached follows the iteration path:
  // 2.33 MJ in 26.96 + 13.18 s with the fully differenced, symmetrised
  // Hessian of before, 2.55 MJ earlier still.
  ExpectConvergedNear(r, 2.10, {24.96, 13.18});
  // Through the conversion the blown wing flies beyond stall (paper, 5.2).
  EXPECT_GT(r.phases[0].stall_seconds, 1.0);
}

// The certified take-off configuration of docs/tiltwing.md (the
// vtol_takeoff API defaults): the full problem from the INDI flights, three
// mesh-refinement passes (warm-started with the previous multipliers and
// stopped on the scaled KKT error), 8 kW rate penalties, rows backed off, the
// actuators bounded on their whole interpolants.
TEST(VtolRegression, TakeoffFromTheFlownGuessIsCertifiedOnTheRefinedMesh) {
  VtolSolveOptions o;
  o.divide_and_conquer = false;
  o.intervals = {8, 8, 12, 10};
  o.refine_passes = 3;
  o.mesh_tolerance = 2e-3;
  o.rate_penalty_w = 8000.0;
  o.body_rate_penalty_w = 8000.0;
  o.row_backoff = VtolRowBackoff{0.025, 0.05, 2.0};
  o.refine_warm_start = true;
  o.refine_warm_scaled_termination = true;
  o.bound_actuator_interpolants = true;
  o.reverse_mode_hessian = true;
  const VtolResult r = SolveVtolTakeoff(VtolTakeoffSpec{}, o);
  // Measured with the AMF ordering and exact (reverse-mode) Hessians: 6.739
  // MJ in 6.26 + 20.36 + 37.69 + 5.00 s, 141 iterations (113 + 15 + 6 + 7).
  // With the differenced Hessians the same plan in 150 (121 + 15 + 10 + 4;
  // 158 with Ipopt's unscaled criteria on the warm passes, 184 without the
  // interpolant rows).
  // Before it (MUMPS' automatic ordering, not repeatable): 6.755 MJ in 6.56
  // + 14.15 + 43.76 + 5.00 s; where the first climb ends is not determined by
  // energy (docs/tiltwing.md), so the split follows the iteration path.
  ExpectConvergedNear(r, 6.739, {6.26, 20.35, 37.69, 5.0});
  // The warm-started passes after the first: 28 iterations measured (29
  // with the differenced Hessians), 37 with
  // Ipopt's unscaled criteria, 62 cold on the same meshes (before the fixed
  // ordering).
  ASSERT_GE(r.mesh_passes.size(), 2u);
  int later = 0;
  for (size_t i = 1; i < r.mesh_passes.size(); ++i)
    later += r.mesh_passes[i].nlp_iterations;
  EXPECT_LT(later, 37);
  EXPECT_TRUE(r.mesh_converged) << r.message;
  // The certificate (re-integration, dense-grid rows, sharp volume) passes.
  EXPECT_TRUE(r.certificate.passed) << r.certificate.message;
  EXPECT_EQ(r.status, VtolStatus::kSolved) << r.message;
  // Beyond stall in the transition, as in the paper (section 4.4).
  EXPECT_GT(r.phases[0].stall_seconds, 1.0);
}

// The certified landing configuration (the vtol_landing API defaults): the
// full problem from the INDI flights on 8 + 8 intervals, six warm-started
// mesh-refinement passes (stopped on the scaled KKT error), 8 kW rate
// penalties, load factors backed off, the actuator rates and positions bounded
// on their whole interpolants.
TEST(VtolRegression, LandingFromTheFlownGuessIsCertifiedOnTheRefinedMesh) {
  VtolSolveOptions o;
  o.divide_and_conquer = false;
  o.intervals = {8, 8};
  o.refine_passes = 6;
  o.mesh_tolerance = 2e-3;
  o.rate_penalty_w = 8000.0;
  o.body_rate_penalty_w = 8000.0;
  o.row_backoff.load_factor_g = 0.025;
  o.refine_warm_start = true;
  o.refine_warm_scaled_termination = true;
  o.bound_actuator_interpolants = true;
  const VtolResult r = SolveVtolLanding(VtolLandingSpec{}, o);
  // Measured with the AMF ordering: 2.135 MJ in 24.45 + 13.29 s, 400
  // iterations over 6 passes (213 + 41 + 53 + 53 + 24 + 16; 487 with
  // Ipopt's unscaled criteria on the warm passes, the same energy and phase
  // times; 2.120 MJ in 24.49 + 13.30 s, 407 iterations, in one run with the
  // automatic ordering).
  ExpectConvergedNear(r, 2.135, {24.45, 13.29});
  // The warm-started passes after the first: 187 iterations measured, 274
  // with Ipopt's unscaled criteria.
  int later = 0;
  for (size_t i = 1; i < r.mesh_passes.size(); ++i)
    later += r.mesh_passes[i].nlp_iterations;
  EXPECT_LT(later, 274);
  EXPECT_TRUE(r.mesh_converged) << r.message;
  EXPECT_TRUE(r.certificate.passed) << r.certificate.message;
  EXPECT_EQ(r.status, VtolStatus::kSolved) << r.message;
  EXPECT_GT(r.phases[0].stall_seconds, 1.0);
}

}  // namespace
}  // namespace vertiplan::missions
