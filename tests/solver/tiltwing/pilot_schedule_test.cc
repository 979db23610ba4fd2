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

Violations Check(const std::vector<FlightRecord>& recs,
                 const missions::VtolTakeoffSpec& spec) {
  Violations v;
  const m::TiltwingLimits lim;
  auto over = [](double value, double lo, double hi) {
    return std::max({0.0, lo - value, value - hi});
  };
  for (size_t p = 0; p < recs.size(); ++p) {
    for (int k = 0; k < recs[p].num_samples(); ++k) {
      const VectorXd x = recs[p].x.col(k), u = recs[p].u.col(k);
      double e = std::max({over(x[m::kU], -10, 60), over(x[m::kV], -10, 10),
                           over(x[m::kW], -6, 6)});
      for (int i : {m::kP, m::kQ, m::kR}) {
        e = std::max(e, over(x[i], -30 * kDeg, 30 * kDeg) / kDeg);
      }
      e = std::max(e, over(x[m::kPhi], -20 * kDeg, 20 * kDeg) / kDeg);
      e = std::max(e, over(x[m::kTheta], -10 * kDeg, 10 * kDeg) / kDeg);
      v.envelope = std::max(v.envelope, e);
      double a = 0.0;
      for (int i = 0; i < 4; ++i) {
        a = std::max(a, over(x[m::kActuator0 + i], 0, lim.omega_max_radps));
        a = std::max(a, over(u[i], -lim.omega_rate_max, lim.omega_rate_max));
      }
      a = std::max(a, over(x[m::kActuator0 + m::kTilt], 0, lim.tilt_max_rad));
      v.actuators = std::max(v.actuators, a);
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
void ExpectFourPhases(const missions::VtolTakeoffSpec& spec) {
  const m::TiltwingModel model;
  const std::vector<FlightRecord> recs =
      FlyTakeoff(model, spec, FlightSimOptions{});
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
  EXPECT_NEAR(e3[m::kX], spec.waypoint_n.x(), 600.0);
  // Phase 4 stays in the envelope: bank within 20 deg, no descent to speak
  // of, V >= V_FTO.
  for (int k = 0; k < recs[3].num_samples(); ++k) {
    const VectorXd x = recs[3].x.col(k);
    EXPECT_LE(std::abs(x[m::kPhi]), 20 * kDeg + 1e-9) << k;
    EXPECT_GE(x.head(3).norm(), spec.v_fto_mps) << k;
  }
}

TEST(PilotSchedule, TakeoffGuessFliesAllFourPhases) {
  ExpectFourPhases(missions::VtolTakeoffSpec{});
}

TEST(PilotSchedule, ChangedWaypointStillFliesAllFourPhases) {
  missions::VtolTakeoffSpec spec;
  spec.waypoint_n = {2600.0, 900.0, -420.0};
  ExpectFourPhases(spec);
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
