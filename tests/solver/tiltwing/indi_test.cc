#include <gtest/gtest.h>

#include <cmath>

#include "solver/guess/flight_sim.h"
#include "solver/models/tiltwing_trim.h"

namespace vertiplan::guess {
namespace {

using Eigen::VectorXd;
using models::kActuator0;
using models::kNumActuators;

VectorXd HoverState(const models::TiltwingModel& m, double height) {
  const models::TiltwingTrim t = models::TrimTiltwing(
      m, 0.0, models::TrimMode::kDifferentialThrust, {M_PI / 2, 232, 218});
  VectorXd x = models::TrimState(0.0, 0.0, t.actuators);
  x[models::kZ] = -height;
  return x;
}

// Control-frame velocity of a state.
Eigen::Vector3d ControlFrameVelocity(const VectorXd& x) {
  const double f = x[models::kPhi], th = x[models::kTheta];
  const double sf = std::sin(f), cf = std::cos(f), st = std::sin(th),
               ct = std::cos(th);
  Eigen::Matrix3d m;  // body -> level heading frame
  m << ct, sf * st, cf * st, 0, cf, -sf, -st, sf * ct, cf * ct;
  return m * x.segment<3>(models::kU);
}

void ExpectWithinLimits(const models::TiltwingModel& m, const FlightRecord& rec,
                        const IndiOptions& opt) {
  const auto& lim = opt.limits;
  for (int k = 0; k < rec.num_samples(); ++k) {
    const VectorXd x = rec.x.col(k), u = rec.u.col(k);
    for (int i = 0; i < 4; ++i) {
      ASSERT_GE(x[kActuator0 + i], -1e-9);
      ASSERT_LE(x[kActuator0 + i], lim.omega_max_radps + 1e-9);
      ASSERT_LE(std::abs(u[i]), lim.omega_rate_max + 1e-9);
    }
    ASSERT_GE(x[kActuator0 + models::kTilt], -1e-9);
    ASSERT_LE(x[kActuator0 + models::kTilt], lim.tilt_max_rad + 1e-9);
    ASSERT_LE(std::abs(u[models::kTilt]), lim.tilt_rate_max + 1e-9);
    for (int i : {models::kAileron, models::kElevator}) {
      ASSERT_LE(std::abs(x[kActuator0 + i]), lim.flap_max_rad + 1e-9);
      ASSERT_LE(std::abs(u[i]), lim.flap_rate_max + 1e-9);
    }
    ASSERT_LE(std::abs(x[models::kPhi]), 20.0 * M_PI / 180);
    ASSERT_LE(std::abs(x[models::kTheta]), 10.0 * M_PI / 180);
    const models::TiltwingLoads<double> l = m.Loads<double>(x, u);
    double total = 0.0;
    for (int i = 0; i < 8; ++i) {
      ASSERT_LE(l.motor_torque[i], lim.torque_max_nm * 1.02) << k;
      total += l.motor_power[i];
    }
    ASSERT_LE(total, lim.total_power_max_w * 1.02) << k;
  }
}

struct StepCase {
  PilotCommand cmd;
  int axis;              // which control-frame component is stepped
  double max_overshoot;  // fraction of the step
};

class IndiStep : public ::testing::TestWithParam<StepCase> {};

TEST_P(IndiStep, TracksCommandedVelocityStepWithinLimits) {
  const models::TiltwingModel m;
  FlightSimOptions opt;
  opt.max_duration_s = 25.0;
  ASSERT_EQ(opt.Validate(), "");
  const StepCase c = GetParam();
  const FlightRecord rec = FlyPhase(
      m, HoverState(m, 30.0), [&](double, const VectorXd&) { return c.cmd; },
      [](double, const VectorXd&) { return false; }, opt);
  ASSERT_EQ(rec.status, FlightStatus::kTimedOut);
  const Eigen::Vector3d target(c.cmd.u_c, c.cmd.v_c, c.cmd.w_c);
  const Eigen::Vector3d vf = ControlFrameVelocity(rec.final_state());
  EXPECT_LT((vf - target).cwiseAbs().maxCoeff(), 0.3)
      << vf.transpose() << " vs " << target.transpose();
  // Bounded overshoot (lateral is slower: it goes through the bank angle).
  double peak = 0.0;
  for (int k = 0; k < rec.num_samples(); ++k) {
    const double v = ControlFrameVelocity(rec.x.col(k))[c.axis];
    peak = std::max(peak, v * (target[c.axis] > 0 ? 1.0 : -1.0));
  }
  EXPECT_LT(peak, (1.0 + c.max_overshoot) * std::abs(target[c.axis]));
  ExpectWithinLimits(m, rec, opt.indi);
  // Energy is the integral of the recorded power (independent check).
  double e = 0.0;
  for (int k = 1; k < rec.num_samples(); ++k) {
    e += 0.5 * (rec.electric_power_w[k] + rec.electric_power_w[k - 1]) *
         (rec.t[k] - rec.t[k - 1]);
  }
  EXPECT_NEAR(e, rec.energy_j, 1e-6 * e);
  EXPECT_GT(rec.energy_j / rec.t[rec.num_samples() - 1], 100e3);
}

INSTANTIATE_TEST_SUITE_P(
    Steps, IndiStep,
    ::testing::Values(StepCase{PilotCommand{5.0, 0.0, 0.0, 0.0, 0.0}, 0, 0.1},
                      StepCase{PilotCommand{0.0, 0.0, -3.0, 0.0, 0.0}, 2, 0.1},
                      StepCase{PilotCommand{0.0, 2.0, 0.0, 0.0, 0.0}, 1, 0.25},
                      StepCase{PilotCommand{0.0, 0.0, 2.0, 0.0, 0.0}, 2, 0.1}));

TEST(Indi, OptionsValidate) {
  IndiOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.dt_s = 0.1;
  EXPECT_NE(o.Validate().find("dt_s"), std::string::npos);
  o = {};
  o.k_rate[1] = 0.0;
  EXPECT_NE(o.Validate().find("k_rate"), std::string::npos);
}

TEST(Indi, ResampleKeepsEndsAndShapes) {
  const models::TiltwingModel m;
  FlightSimOptions opt;
  opt.max_duration_s = 3.0;
  const FlightRecord rec = FlyPhase(
      m, HoverState(m, 10.0),
      [](double, const VectorXd&) {
        return PilotCommand{1.0, 0, -1.0};
      },
      [](double t, const VectorXd&) { return t >= 2.0; }, opt, 5.0);
  ASSERT_EQ(rec.status, FlightStatus::kReachedEnd);
  const ocp::PhaseTrajectory p = Resample(rec, 21);
  ASSERT_EQ(p.num_nodes(), 21);
  EXPECT_DOUBLE_EQ(p.start_time(), 5.0);
  EXPECT_NEAR(p.end_time(), 7.0, 1e-9);
  EXPECT_LT((p.x.col(20) - rec.final_state()).norm(), 1e-9);
}

}  // namespace
}  // namespace vertiplan::guess
