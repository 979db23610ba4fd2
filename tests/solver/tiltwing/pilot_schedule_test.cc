#include <gtest/gtest.h>

#include <cmath>

#include "solver/guess/pilot_schedule.h"

namespace vertiplan::guess {
namespace {

namespace m = models;
using Eigen::VectorXd;
constexpr double kDeg = M_PI / 180.0;

// Largest violation of the Table 4 envelope (body velocities, rates,
// attitude), the Table 5 actuator limits and the take-off phase path
// constraints of Table 7 over every recorded sample; 0 when feasible.
struct Violations {
  double envelope = 0.0, actuators = 0.0, phase_path = 0.0;
};

double Over(double value, double lo, double hi) {
  return std::max({0.0, lo - value, value - hi});
}

// Table 4 envelope (body velocities in m/s, rates and attitude in deg) and
// Table 5 actuator positions and rates at one sample.
double EnvelopeViolation(const VectorXd& x) {
  double e = std::max({Over(x[m::kU], -10, 60), Over(x[m::kV], -10, 10),
                       Over(x[m::kW], -6, 6)});
  for (int i : {m::kP, m::kQ, m::kR}) {
    e = std::max(e, Over(x[i], -30 * kDeg, 30 * kDeg) / kDeg);
  }
  e = std::max(e, Over(x[m::kPhi], -20 * kDeg, 20 * kDeg) / kDeg);
  e = std::max(e, Over(x[m::kTheta], -10 * kDeg, 10 * kDeg) / kDeg);
  return e;
}

double ActuatorViolation(const VectorXd& x, const VectorXd& u) {
  const m::TiltwingLimits lim;
  double a = 0.0;
  for (int i = 0; i < 4; ++i) {
    a = std::max(a, Over(x[m::kActuator0 + i], 0, lim.omega_max_radps));
    a = std::max(a, Over(u[i], -lim.omega_rate_max, lim.omega_rate_max));
  }
  a = std::max(a, Over(x[m::kActuator0 + m::kTilt], 0, lim.tilt_max_rad));
  a = std::max(a, Over(u[m::kTilt], -lim.tilt_rate_max, lim.tilt_rate_max));
  for (int i : {m::kAileron, m::kElevator}) {
    a = std::max(
        a, Over(x[m::kActuator0 + i], -lim.flap_max_rad, lim.flap_max_rad));
    a = std::max(a, Over(u[i], -lim.flap_rate_max, lim.flap_rate_max));
  }
  return a;
}

Violations Check(const std::vector<FlightRecord>& recs,
                 const missions::VtolTakeoffSpec& spec) {
  Violations v;
  auto over = Over;
  for (size_t p = 0; p < recs.size(); ++p) {
    for (int k = 0; k < recs[p].num_samples(); ++k) {
      const VectorXd x = recs[p].x.col(k), u = recs[p].u.col(k);
      v.envelope = std::max(v.envelope, EnvelopeViolation(x));
      v.actuators = std::max(v.actuators, ActuatorViolation(x, u));
      const double h = -x[m::kZ];
      double c = 0.0;
      if (p == 0) c = over(h, -1e9, spec.h_toss_max_m);
      if (p == 1) c = over(h, spec.volume.SurfaceHeight(x[m::kX]), 1e9);
      if (p == 0 && h < spec.volume.h2_m) {
        c = std::max(c, over(x[m::kX], -spec.volume.HalfLengthX(h),
                             spec.volume.HalfLengthX(h)));
      }
      v.phase_path = std::max(v.phase_path, c);
    }
  }
  return v;
}

// Flies take-off phases 1 and 2 (initial take-off to V_TOSS, first climb
// segment) from plans generated for `spec` and checks their Table 7 end
// conditions and every path constraint on every sample.
void ExpectTakeoffGuess(const missions::VtolTakeoffSpec& spec) {
  ASSERT_EQ(spec.Validate(), "");
  const m::TiltwingModel model;
  std::vector<FlightRecord> recs;
  VectorXd x = TakeoffInitialState(model);
  double t0 = 0.0;
  for (int p = 0; p < 2; ++p) {
    const PhasePlan plan = TakeoffPhasePlan(p, spec, x);
    FlightSimOptions o;
    o.max_duration_s = plan.max_duration_s;
    o.indi.roll_limit_rad = plan.roll_limit_rad;
    recs.push_back(FlyPhase(model, x, plan.pilot, plan.end, o, t0));
    ASSERT_EQ(recs.back().status, FlightStatus::kReachedEnd) << "phase " << p;
    x = recs.back().final_state();
    t0 = recs.back().t[recs.back().num_samples() - 1];
  }
  const VectorXd e0 = recs[0].final_state(), e1 = recs[1].final_state();
  EXPECT_GE(e0.head(3).norm(), spec.v_toss_mps);
  EXPECT_LE(-e0[m::kZ], spec.h_toss_max_m);
  EXPECT_GE(-e1[m::kZ], spec.h_climb1_m);
  // First climb segment: V >= V_TOSS and the 4.5 % gradient throughout.
  for (int k = 0; k < recs[1].num_samples(); ++k) {
    const VectorXd xk = recs[1].x.col(k);
    EXPECT_GE(xk.head(3).norm(), spec.v_toss_mps - 0.5) << k;
    const double vx = xk[m::kU], vz = xk[m::kW];  // theta, phi ~ 0 here
    EXPECT_GE(-vz / vx, spec.gradient1) << k;
  }
  const Violations v = Check(recs, spec);
  EXPECT_LT(v.envelope, 1e-9) << "envelope";
  EXPECT_LT(v.actuators, 1e-9) << "actuators";
  EXPECT_LT(v.phase_path, 1e-9) << "phase path constraints";
}

TEST(PilotSchedule, TakeoffGuessFliesInitialTakeoffAndFirstClimb) {
  ExpectTakeoffGuess(missions::VtolTakeoffSpec{});
}

TEST(PilotSchedule, ChangedHeightsAndVolumeStillGiveFeasibleGuess) {
  // Another vertiport: larger aircraft dimension D, a higher V_TOSS height
  // and first-climb target; the plans are regenerated from the geometry.
  missions::VtolTakeoffSpec spec;
  spec.volume.d_m = 10.0;
  spec.h_toss_max_m = 50.0;
  spec.h_climb1_m = 130.0;
  ExpectTakeoffGuess(spec);
  missions::VtolTakeoffSpec low;
  low.h_toss_max_m = 39.0;
  low.h_climb1_m = 70.0;
  ExpectTakeoffGuess(low);
}

// All four take-off phases flown in turn: each reaches its end condition,
// and the turn ends on the waypoint's heading, past its Y and near its height.
// The along-track (X) error and the envelope excursions of the conversion in
// phase 3 are what the phase sub-problems must repair (docs/tiltwing.md).
void ExpectFourPhases(const missions::VtolTakeoffSpec& spec,
                      const FlightSimOptions& options = {}) {
  const m::TiltwingModel model;
  const std::vector<FlightRecord> recs = FlyTakeoff(model, spec, options);
  ASSERT_EQ(recs.size(), 4u);
  for (const FlightRecord& r : recs) {
    ASSERT_EQ(r.status, FlightStatus::kReachedEnd);
  }
  const VectorXd e2 = recs[2].final_state(), e3 = recs[3].final_state();
  EXPECT_GE(-e2[m::kZ], spec.h_climb2_m);
  EXPECT_GE(e2.head(3).norm(), spec.v_fto_mps);
  EXPECT_GE(e3[m::kY], spec.waypoint_n.y());
  EXPECT_NEAR(e3[m::kPsi], spec.waypoint_heading_rad, 15 * kDeg);
  EXPECT_NEAR(-e3[m::kZ], -spec.waypoint_n.z(), 30.0);
  EXPECT_NEAR(e3[m::kX], spec.waypoint_n.x(), 300.0);
  // Phases 3 and 4 (the conversion included) stay in the Table 4 envelope
  // and the actuator limits; the turn above V_FTO.
  for (int p : {2, 3}) {
    double env = 0.0, act = 0.0;
    for (int k = 0; k < recs[p].num_samples(); ++k) {
      env = std::max(env, EnvelopeViolation(recs[p].x.col(k)));
      act =
          std::max(act, ActuatorViolation(recs[p].x.col(k), recs[p].u.col(k)));
    }
    EXPECT_LT(env, 1e-9) << "phase " << p + 1 << " envelope";
    EXPECT_LT(act, 1e-9) << "phase " << p + 1 << " actuators";
  }
  for (int k = 0; k < recs[3].num_samples(); ++k) {
    EXPECT_GE(recs[3].x.col(k).head(3).norm(), spec.v_fto_mps) << k;
  }
}

TEST(PilotSchedule, TakeoffGuessFliesAllFourPhases) {
  ExpectFourPhases(missions::VtolTakeoffSpec{});
}

TEST(PilotSchedule, TakeoffFliesForAnyTiltAllocationWeight) {
  // The conversion is flown on the tilt schedule, so the allocation's tilt
  // penalty (3 by default; the spec suggests 25) no longer decides whether
  // the take-off flies.
  for (double penalty : {8.0, 25.0}) {
    SCOPED_TRACE(penalty);
    FlightSimOptions o;
    o.indi.tilt_penalty = penalty;
    ExpectFourPhases(missions::VtolTakeoffSpec{}, o);
  }
}

TEST(PilotSchedule, ChangedWaypointStillFliesAllFourPhases) {
  missions::VtolTakeoffSpec spec;
  spec.waypoint_n = {2600.0, 900.0, -420.0};
  ExpectFourPhases(spec);
}

// Obstacle-free: above the approach/departure surface, or below it inside
// the procedure volume (|x|, |y| within its half-widths at that height).
double ObstacleViolation(const missions::VtolProcedureVolume& pv,
                         const VectorXd& x) {
  const double h = -x[m::kZ];
  if (h >= pv.SurfaceHeight(x[m::kX])) return 0.0;
  return std::max({Over(x[m::kX], -pv.HalfLengthX(h), pv.HalfLengthX(h)),
                   Over(x[m::kY], -pv.HalfWidthY(h), pv.HalfWidthY(h)),
                   Over(h, -1e9, pv.h2_m)});
}

// Both landing phases (Table 8) from plans generated for `spec`: the
// approach ends at the LDP height at V <= V_REF, the landing on the pad at
// rest; every sample inside the envelope, the actuator limits and the
// obstacle-free region, and the landing phase within the sink limit.
void ExpectLanding(const missions::VtolLandingSpec& spec) {
  ASSERT_EQ(spec.Validate(), "");
  const m::TiltwingModel model;
  const std::vector<FlightRecord> recs =
      FlyLanding(model, spec, FlightSimOptions{});
  ASSERT_EQ(recs.size(), 2u);
  for (const FlightRecord& r : recs) {
    ASSERT_EQ(r.status, FlightStatus::kReachedEnd);
  }
  const VectorXd s = recs[0].x.col(0);
  EXPECT_NEAR(s[m::kX], spec.start_n.x(), 1e-9);
  EXPECT_NEAR(s[m::kZ], spec.start_n.z(), 1e-9);
  EXPECT_NEAR(s[m::kU], spec.start_speed_mps, 1e-9);
  const VectorXd e0 = recs[0].final_state(), e1 = recs[1].final_state();
  EXPECT_NEAR(-e0[m::kZ], spec.h_ldp_m, 0.5);
  EXPECT_LE(e0.head(3).norm(), spec.v_ref_mps);
  // On the pad (within the FATO half-width D/2), nearly at rest, level.
  EXPECT_NEAR(-e1[m::kZ], 0.0, 0.05);
  EXPECT_LE(std::hypot(e1[m::kX], e1[m::kY]), 0.5 * spec.volume.d_m);
  EXPECT_LE(e1.head(3).norm(), 2.5);
  EXPECT_LE(std::abs(e1[m::kPhi]), 2 * kDeg);
  EXPECT_LE(std::abs(e1[m::kTheta]), 2 * kDeg);
  for (size_t p = 0; p < recs.size(); ++p) {
    double env = 0.0, act = 0.0, obs = 0.0, sink = 0.0;
    for (int k = 0; k < recs[p].num_samples(); ++k) {
      const VectorXd x = recs[p].x.col(k);
      env = std::max(env, EnvelopeViolation(x));
      act = std::max(act, ActuatorViolation(x, recs[p].u.col(k)));
      obs = std::max(obs, ObstacleViolation(spec.volume, x));
      if (p == 1) {
        // N-frame sink rate (theta, phi ~ 0 in the landing phase).
        const double f = x[m::kPhi], th = x[m::kTheta];
        const double vz = -std::sin(th) * x[m::kU] +
                          std::sin(f) * std::cos(th) * x[m::kV] +
                          std::cos(f) * std::cos(th) * x[m::kW];
        sink = std::max(sink, vz);
      }
    }
    EXPECT_LT(env, 1e-9) << "landing phase " << p + 1 << " envelope";
    EXPECT_LT(act, 1e-9) << "landing phase " << p + 1 << " actuators";
    EXPECT_LT(obs, 1e-9) << "landing phase " << p + 1 << " obstacle-free";
    if (p == 1) {
      EXPECT_LE(sink, spec.max_sink_mps);
    }
  }
}

TEST(PilotSchedule, LandingGuessFliesApproachAndLanding) {
  ExpectLanding(missions::VtolLandingSpec{});
}

TEST(PilotSchedule, ChangedLandingStartStillFlies) {
  // Farther and higher, and nearer and lower, than Table 8's start.
  missions::VtolLandingSpec far;
  far.start_n = {-1500.0, 0.0, -260.0};
  ExpectLanding(far);
  missions::VtolLandingSpec near;
  near.start_n = {-700.0, 0.0, -150.0};
  ExpectLanding(near);
}

TEST(PilotSchedule, SpecsValidate) {
  EXPECT_EQ(missions::VtolTakeoffSpec{}.Validate(), "");
  EXPECT_EQ(missions::VtolLandingSpec{}.Validate(), "");
  missions::VtolTakeoffSpec t;
  t.waypoint_n.z() = -100.0;
  EXPECT_NE(t.Validate().find("waypoint_n"), std::string::npos);
  missions::VtolLandingSpec l;
  l.start_n.z() = -120.0;  // below the approach surface at x = -1000 m
  EXPECT_NE(l.Validate().find("approach surface"), std::string::npos);
}

}  // namespace
}  // namespace vertiplan::guess
