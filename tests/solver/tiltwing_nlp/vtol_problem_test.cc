// The VTOL problem pieces: MOC-2 floors, path rows and their derivatives,
// the soft end penalty, the mission builders and the landing trim guess.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/guess/pilot_schedule.h"
#include "solver/missions/vtol_certificate.h"
#include "solver/missions/vtol_constraints.h"
#include "solver/missions/vtol_end_penalty.h"
#include "solver/missions/vtol_landing.h"
#include "solver/missions/vtol_mission.h"
#include "solver/missions/vtol_takeoff.h"
#include "solver/nlp/settings.h"

namespace vertiplan::missions {
namespace {

namespace m = models;

// The sharp volume: |x| <= X(h) below h2, the surface beyond 2D, capped.
double SharpFloor(const VtolProcedureVolume& v, double x) {
  const double a = std::abs(x);
  if (a <= v.d_m) return 0.0;
  if (a <= 2 * v.d_m) return v.h1_m + (a / v.d_m - 1) * (v.h2_m - v.h1_m);
  return std::min(v.SurfaceHeight(a), v.outer_h_m);
}

TEST(VtolFloor, PadAdmissibleAndSmoothFloorOnOrAboveTheSharpOne) {
  const VtolProcedureVolume v;
  // On the pad the floor is at (not above) the ground.
  EXPECT_LE(VtolSurfaceFloorValue(v, 0.0), 0.0);
  EXPECT_GT(VtolSurfaceFloorValue(v, 0.0), -1e-3);
  EXPECT_NEAR(VtolLateralFloorValue(v, 0.0), 0.0, 1e-12);
  double worst = -1e9;
  for (double x = -1500.0; x <= 1500.0; x += 0.05) {
    worst = std::max(worst, SharpFloor(v, x) - VtolSurfaceFloorValue(v, x));
  }
  // Conservative except where the cap rounds its corner (< 0.1 m).
  EXPECT_LT(worst, 0.1);
  // Not needlessly high: within 2 m of the sharp floor beyond the step.
  for (double x : {20.0, 100.0, -400.0, 900.0}) {
    EXPECT_LT(VtolSurfaceFloorValue(v, x) - SharpFloor(v, x), 2.0) << x;
  }
  // Lateral: h2 at 1.5 D, a wall beyond.
  EXPECT_GT(VtolLateralFloorValue(v, 1.5 * v.d_m), v.h2_m - 0.5);
  EXPECT_GT(VtolLateralFloorValue(v, 1.5 * v.d_m + 5.0), v.outer_h_m / 4);
}

Eigen::VectorXd TransitionState() {
  const m::TiltwingModel model;
  Eigen::VectorXd x = guess::TakeoffInitialState(model);
  x[m::kU] = 14.0;
  x[m::kW] = 1.2;
  x[m::kQ] = 0.05;
  x[m::kTheta] = -0.05;
  x[m::kX] = 12.0;
  x[m::kY] = 1.0;
  x[m::kZ] = -25.0;
  x[m::kActuator0 + m::kTilt] = 1.0;  // post-stall blown wing
  return x;
}

TEST(VtolPathConstraint, RowsAtHoverAndJacobianAgainstDifferences) {
  auto model = std::make_shared<const m::TiltwingModel>();
  VtolPhaseRows rows;
  rows.airspeed_max_mps = 11.0;
  rows.climb_gradient_min = 0.045;
  rows.z_rate_max_mps = 0.0;
  rows.surface = rows.lateral = true;
  const TiltwingPathConstraint c(model, m::TiltwingLimits{},
                                 VtolProcedureVolume{}, rows);
  ASSERT_EQ(c.size(), 28 + 5);
  EXPECT_EQ(c.RowName(0), "n_x");
  EXPECT_EQ(c.RowName(27), "total_power");
  EXPECT_EQ(c.RowName(32), "procedure_lateral");
  Eigen::VectorXd g(c.size()), p(0);
  const Eigen::VectorXd hover = guess::TakeoffInitialState(*model);
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(7);
  c.Evaluate(hover, u0, p, g);
  EXPECT_NEAR(g[2], 1.0, 1e-6);  // n_z = 1 in the hover trim
  EXPECT_NEAR(g[0], 0.0, 1e-6);
  for (int i = 0; i < 8; ++i) EXPECT_GT(g[3 + i], 0.2);  // T >= 20 N
  EXPECT_NEAR(g[28], 0.0, 1e-12);                        // at rest
  EXPECT_GE(g[31], 0.0);                                 // on the pad
  EXPECT_NEAR(g[32], 0.0, 1e-12);
  // Ad1 against central differences at a post-stall transition state.
  const Eigen::VectorXd x = TransitionState();
  Eigen::VectorXd u(7);
  u << 20, -10, 5, 0, -0.2, 0.1, -0.1;
  const int n = 26;
  ocp::Ad1Vector xa(19), ua(7), pa(0), ga(c.size());
  for (int i = 0; i < 19; ++i)
    xa[i] = ocp::Ad1(x[i], Eigen::VectorXd::Unit(n, i));
  for (int i = 0; i < 7; ++i)
    ua[i] = ocp::Ad1(u[i], Eigen::VectorXd::Unit(n, 19 + i));
  c.Evaluate(xa, ua, pa, ga);
  Eigen::VectorXd gp(c.size()), gm(c.size());
  double worst = 0.0;
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd xp = x, xm = x, up = u, um = u;
    const double h = 1e-6 * std::max(1.0, std::abs(j < 19 ? x[j] : u[j - 19]));
    if (j < 19) {
      xp[j] += h;
      xm[j] -= h;
    } else {
      up[j - 19] += h;
      um[j - 19] -= h;
    }
    c.Evaluate(xp, up, p, gp);
    c.Evaluate(xm, um, p, gm);
    for (int i = 0; i < c.size(); ++i) {
      const double fd = (gp[i] - gm[i]) / (2 * h);
      const double ad = ga[i].derivatives()[j];
      worst = std::max(worst, std::abs(fd - ad) / std::max(1.0, std::abs(fd)));
    }
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(VtolEndPenalty, ZeroWhenMetQuadraticOutsideAndExactGradient) {
  const int nx = 19;
  VtolEndPenalty pen(
      nx,
      {{m::kZ, -1e9, -91.5, 1.0}, {VtolEndTarget::kAirspeed, 11.0, 11.0, 0.1}},
      2.0);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(2 * nx + 1);
  e[nx + m::kU] = 11.0;
  e[nx + m::kZ] = -100.0;
  EXPECT_NEAR(pen.Evaluate(e), 0.0, 1e-6);
  EXPECT_NEAR(pen.MaxScaledViolation(e.segment(nx, nx)), 0.0, 1e-9);
  e[nx + m::kZ] = -90.5;  // 1 m short
  e[nx + m::kU] = 11.1;   // 0.1 m/s fast
  EXPECT_NEAR(pen.Evaluate(e), 2.0 * (1.0 + 1.0), 1e-3);
  EXPECT_NEAR(pen.MaxScaledViolation(e.segment(nx, nx)), 1.0, 1e-3);
  ocp::Ad1Vector ea(e.size());
  for (int i = 0; i < e.size(); ++i)
    ea[i] = ocp::Ad1(e[i], Eigen::VectorXd::Unit(e.size(), i));
  const ocp::Ad1 v = pen.Evaluate(ea);
  for (int i : {nx + m::kZ, nx + m::kU}) {
    Eigen::VectorXd ep = e, em = e;
    ep[i] += 1e-6;
    em[i] -= 1e-6;
    EXPECT_NEAR(v.derivatives()[i],
                (pen.Evaluate(ep) - pen.Evaluate(em)) / 2e-6, 1e-4);
  }
}

TEST(VtolMissions, TakeoffAndLandingProblemsAreConsistent) {
  auto model = std::make_shared<const m::TiltwingModel>();
  const VtolMission to = TakeoffMission(VtolTakeoffSpec{});
  ASSERT_EQ(to.Validate(), "");
  const ocp::MultiPhaseProblem pt = BuildVtolProblem(to, model);
  EXPECT_EQ(pt.Validate(), "");
  ASSERT_EQ(pt.num_phases(), 4);
  EXPECT_EQ(pt.linkages.size(), 3u);
  EXPECT_TRUE(pt.phases[0].initial.is_fixed(m::kZ));
  EXPECT_FALSE(pt.phases[0].initial.is_fixed(m::kActuator0));
  EXPECT_EQ(pt.phases[0].state_lower[m::kZ], -41.2);
  EXPECT_EQ(pt.phases[3].final.lower[m::kX], 2000.0);
  EXPECT_EQ(pt.phases[3].final.upper[m::kY], 600.0);
  const VtolMission la = LandingMission(VtolLandingSpec{});
  ASSERT_EQ(la.Validate(), "");
  const ocp::MultiPhaseProblem pl = BuildVtolProblem(la, model);
  EXPECT_EQ(pl.Validate(), "");
  ASSERT_EQ(pl.num_phases(), 2);
  EXPECT_EQ(pl.phases[0].initial.lower[m::kU], 46.0);
  EXPECT_EQ(pl.phases[1].final.upper[m::kZ], 0.0);
  VtolMission bad = la;
  bad.phases[0].duration.lower = 0.0;
  EXPECT_NE(bad.Validate().find("phases[0].duration"), std::string::npos);
}

TEST(VtolMissions, EnvelopeBackOffTightensTheNlpBoundsOnly) {
  auto model = std::make_shared<const m::TiltwingModel>();
  const VtolMission la = LandingMission(VtolLandingSpec{});
  const ocp::MultiPhaseProblem sharp = BuildVtolProblem(la, model);
  const ocp::MultiPhaseProblem tight =
      BuildVtolProblem(la, model, 0.0, 0.0, 0.01);
  const VtolEnvelope env = VtolTable4Envelope();
  const double deg = M_PI / 180.0;
  EXPECT_NEAR(env.upper[m::kTheta], 10.0 * deg, 1e-15);
  EXPECT_NEAR(env.lower[m::kPhi], -20.0 * deg, 1e-15);
  for (const auto* pr : {&sharp, &tight}) {
    EXPECT_EQ(pr->Validate(), "");
  }
  for (int p = 0; p < 2; ++p) {
    for (int i = 0; i < 9; ++i) {
      EXPECT_EQ(sharp.phases[p].state_upper[i], env.upper[i]) << i;
      EXPECT_EQ(tight.phases[p].state_upper[i], 0.99 * env.upper[i]) << i;
      EXPECT_EQ(tight.phases[p].state_lower[i], 0.99 * env.lower[i]) << i;
    }
    // Beyond Table 4 nothing moves.
    EXPECT_EQ(tight.phases[p].state_upper[m::kZ],
              sharp.phases[p].state_upper[m::kZ]);
  }
  // The fixed start stays inside the tightened box.
  for (int i = 0; i < 9; ++i) {
    EXPECT_GE(la.initial_state[i], tight.phases[0].state_lower[i]) << i;
    EXPECT_LE(la.initial_state[i], tight.phases[0].state_upper[i]) << i;
  }
  // Path rows: the load factors (and the climb row) tightened for the NLP,
  // the certificate's bounds sharp.
  VtolPhaseRows rows;
  rows.climb_gradient_min = 0.1;
  const TiltwingPathConstraint c(model, m::TiltwingLimits{},
                                 VtolProcedureVolume{}, rows,
                                 VtolRowBackoff{0.025, 0.05, 1.0});
  EXPECT_NEAR(c.lower()[2], 0.825, 1e-12);
  EXPECT_NEAR(c.upper()[2], 1.275, 1e-12);
  EXPECT_NEAR(c.certified_lower()[2], 0.8, 1e-12);
  EXPECT_NEAR(c.certified_upper()[0], 0.35, 1e-12);
  EXPECT_NEAR(c.lower()[c.size() - 1], 0.005, 1e-12);
  EXPECT_EQ(c.certified_lower()[c.size() - 1], 0.0);
  VtolSolveOptions o;
  EXPECT_EQ(o.Validate(2), "");
  o.row_backoff.volume_m = -1.0;
  EXPECT_NE(o.Validate(2).find("row_backoff.volume_m"), std::string::npos);
  o.row_backoff.volume_m = 1.0;
  o.envelope_backoff = 0.2;
  EXPECT_NE(o.Validate(2).find("envelope_backoff"), std::string::npos);
  o.envelope_backoff = 0.01;
  EXPECT_EQ(o.mumps_pivot_order, 2);  // AMF: repeatable runs
  o.mumps_pivot_order = 1;            // a user-given ordering: none here
  EXPECT_NE(o.Validate(2).find("mumps_pivot_order"), std::string::npos);
  nlp::Settings st;
  EXPECT_EQ(st.Validate(), "");
  st.mumps_pivot_order = 8;
  EXPECT_NE(st.Validate().find("mumps_pivot_order"), std::string::npos);
  st.mumps_pivot_order = 2;
  st.bound_integrator_states = {{-1, 0}};
  EXPECT_NE(st.Validate().find("bound_integrator_states"), std::string::npos);
}

TEST(VtolMissions, RateBackOffTightensTheNlpControlBoundsOnly) {
  auto model = std::make_shared<const m::TiltwingModel>();
  const VtolMission la = LandingMission(VtolLandingSpec{});
  VtolRowBackoff bo;
  bo.rate_fraction = 0.02;
  const ocp::MultiPhaseProblem sharp = BuildVtolProblem(la, model);
  const ocp::MultiPhaseProblem tight =
      BuildVtolProblem(la, model, 0.0, 0.0, 0.0, bo);
  Eigen::VectorXd lo, hi;
  VtolTable5Rates(la.limits, lo, hi);
  ASSERT_EQ(lo.size(), m::kNumActuators);
  EXPECT_EQ(hi[m::kElevator], la.limits.flap_rate_max);
  EXPECT_EQ(lo[m::kTilt], -la.limits.tilt_rate_max);
  EXPECT_EQ(hi[0], la.limits.omega_rate_max);
  EXPECT_EQ(tight.Validate(), "");
  for (int p = 0; p < 2; ++p) {
    for (int j = 0; j < m::kNumActuators; ++j) {
      EXPECT_EQ(sharp.phases[p].control_upper[j], hi[j]) << j;
      EXPECT_EQ(sharp.phases[p].control_lower[j], lo[j]) << j;
      EXPECT_NEAR(tight.phases[p].control_upper[j], 0.98 * hi[j], 1e-12) << j;
      EXPECT_NEAR(tight.phases[p].control_lower[j], 0.98 * lo[j], 1e-12) << j;
    }
  }
  VtolSolveOptions o;
  o.row_backoff.rate_fraction = 0.5;
  EXPECT_NE(o.Validate(2).find("row_backoff.rate_fraction"), std::string::npos);
}

TEST(VtolLandingGuess, TrimSequenceFromStartToRestAboveTheSurface) {
  const VtolLandingSpec spec;
  const VtolGuess g = LandingTrimGuess(spec, m::TiltwingParameters{}, 41);
  ASSERT_TRUE(g.ok) << g.message;
  ASSERT_EQ(g.phases.size(), 2u);
  const auto& a = g.phases[0];
  const auto& b = g.phases[1];
  EXPECT_NEAR(a.x(m::kX, 0), -1000.0, 1e-9);
  EXPECT_NEAR(a.x(m::kU, 0), 46.0, 1e-9);
  EXPECT_NEAR(-a.x(m::kZ, a.num_nodes() - 1), spec.h_ldp_m, 1e-6);
  EXPECT_NEAR(a.end_time(), b.start_time(), 1e-9);
  const Eigen::VectorXd end = b.x.col(b.num_nodes() - 1);
  EXPECT_LT(end.head(m::kActuator0).norm(), 1e-9);
  for (const auto* ph : {&a, &b}) {
    for (int k = 0; k < ph->num_nodes(); ++k) {
      const double h = -ph->x(m::kZ, k), x = ph->x(m::kX, k);
      EXPECT_GE(h, SharpFloor(spec.volume, x) - 1e-6) << k;
      EXPECT_LE(ph->x.col(k).head(3).norm(), 46.0 + 1e-6);
    }
  }
}

TEST(VtolCertificate, StallAngleIsThePolarMaximum) {
  const double a = TiltwingStallAlpha(m::TiltwingParameters{});
  EXPECT_GT(a, 10.0 * M_PI / 180);
  EXPECT_LT(a, 20.0 * M_PI / 180);
}

// The flown take-off guess for a changed waypoint is a valid NLP guess:
// four phases shaped like the problem, joined onto a given start exactly,
// rates consistent with the actuator states.
TEST(VtolTakeoffGuess, ChangedWaypointFlownGuessFitsTheProblem) {
  VtolTakeoffSpec spec;
  spec.waypoint_n = {2600.0, 900.0, -420.0};
  const VtolGuess g = TakeoffFlownGuess(spec, m::TiltwingParameters{}, 41);
  ASSERT_TRUE(g.ok) << g.message;
  ASSERT_EQ(g.phases.size(), 4u);
  auto model = std::make_shared<const m::TiltwingModel>();
  const ocp::MultiPhaseProblem prob =
      BuildVtolProblem(TakeoffMission(spec), model);
  ocp::Trajectory t;
  for (const auto& ph : g.phases) t.phases.push_back(ph);
  EXPECT_EQ(t.Validate(prob), "");
  const auto& last = g.phases[3];
  EXPECT_GE(last.x(m::kY, last.num_nodes() - 1), 900.0 - 1.0);
  // Joined onto another start: starts there, ends where it ended (but X, Y).
  Eigen::VectorXd start = last.x.col(0);
  start[m::kU] += 1.0;
  start[m::kX] += 50.0;
  const ocp::PhaseTrajectory j = JoinGuess(last, start);
  EXPECT_LT((j.x.col(0) - start).norm(), 1e-12);
  const int n = last.num_nodes() - 1;
  EXPECT_NEAR(j.x(m::kU, n), last.x(m::kU, n), 1e-12);
  EXPECT_NEAR(j.x(m::kX, n), last.x(m::kX, n) + 50.0, 1e-12);
  // Rates are central differences of the actuator states.
  const int k = 10;
  const double dt = last.t[k + 1] - last.t[k - 1];
  EXPECT_NEAR(last.u(m::kTilt, k),
              (last.x(m::kActuator0 + m::kTilt, k + 1) -
               last.x(m::kActuator0 + m::kTilt, k - 1)) /
                  dt,
              1e-9);
}

}  // namespace
}  // namespace vertiplan::missions
