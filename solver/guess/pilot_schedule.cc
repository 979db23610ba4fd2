#include "solver/guess/pilot_schedule.h"

#include <algorithm>
#include <cmath>

#include "solver/models/tiltwing_trim.h"

namespace vertiplan::guess {

using Eigen::VectorXd;
namespace m = models;

namespace {

double Height(const VectorXd& x) { return -x[m::kZ]; }
constexpr double kMaxClimb = 11.0;
constexpr double kWingBorne = 42.0;
constexpr double kMaxPitch = 9.0 * M_PI / 180.0;
// Re-conversion: held at this airspeed (thrust-borne and wing-borne level
// trims both exist there) until the wing has tilted past kConvertedTilt.
constexpr double kConversionSpeed = 36.0;
constexpr double kConvertedTilt = 22.0 * M_PI / 180.0;

double Airspeed(const VectorXd& x) { return x.segment<3>(m::kU).norm(); }

// Vertical speed in N (down positive).
double SinkRate(const VectorXd& x) {
  const double f = x[m::kPhi], th = x[m::kTheta];
  return -std::sin(th) * x[m::kU] + std::sin(f) * std::cos(th) * x[m::kV] +
         std::cos(f) * std::cos(th) * x[m::kW];
}

// Yaw rate that steers onto a straight track of direction `track` from a
// cross-track offset (positive: the track lies to the right).
double TrackYawRate(double track, double offset_right, double psi) {
  const double want = track + std::clamp(0.006 * offset_right, -0.35, 0.35);
  return std::clamp(0.3 * (want - psi), -0.06, 0.06);
}

// Time for the INDI velocity reference model (first order, acceleration
// limited) to go from v0 to v1 when commanded v1 + overshoot.
double ReferenceTime(double v0, double v1, double overshoot, double tau,
                     double a_max) {
  double v = v0, t = 0.0;
  const double target = v1 + overshoot;
  while (v < v1 && t < 200.0) {
    v += std::min((target - v) / tau, a_max) * 0.01;
    t += 0.01;
  }
  return t + 0.7;  // acceleration lag of the reference model
}

}  // namespace

VectorXd TakeoffInitialState(const m::TiltwingModel& model) {
  const m::TiltwingTrim t = m::TrimTiltwing(
      model, 0.0, m::TrimMode::kDifferentialThrust, {M_PI / 2, 232, 218});
  return m::TrimState(0.0, 0.0, t.actuators);
}

VectorXd LandingInitialState(const m::TiltwingModel& model,
                             const missions::VtolLandingSpec& spec) {
  const m::TiltwingTrim t =
      m::TrimTiltwing(model, spec.start_speed_mps, m::TrimMode::kElevator,
                      {8.0 * M_PI / 180, 170.0, 0.0});
  VectorXd x = m::TrimState(spec.start_speed_mps, 0.0, t.actuators);
  x.segment<3>(m::kX) = spec.start_n;
  return x;
}

PhasePlan TakeoffPhasePlan(int phase, const missions::VtolTakeoffSpec& spec,
                           const VectorXd& x_start) {
  const missions::VtolProcedureVolume& pv = spec.volume;
  const double g = 9.81;
  PhasePlan plan;
  if (phase == 0) {
    // Climb vertically, then accelerate so that V_TOSS is reached 4 m below
    // its height limit; forward speed waits until the procedure volume has
    // room for the acceleration distance.
    const double climb = 4.0;
    const double t_acc = ReferenceTime(0.0, spec.v_toss_mps, 3.0, 1.5, 0.3 * g);
    // Start the acceleration low enough to reach V_TOSS 3 m below its
    // height limit, but not far below h2 (the volume's x bound is tight
    // there); climb during the acceleration at the rate that fits.
    const double h_go = std::clamp(spec.h_toss_max_m - 4.0 - climb * t_acc,
                                   pv.h1_m + 3.0, pv.h2_m - 8.0);
    const double climb_acc =
        std::clamp((spec.h_toss_max_m - 3.0 - h_go) / t_acc, 0.8, climb);
    plan.name = "initial_takeoff";
    plan.pilot = [=](double, const VectorXd& x) {
      PilotCommand c;
      const double h = Height(x);
      c.w_c = -climb;
      if (h >= h_go) {
        c.w_c = -climb_acc;
        c.u_c = spec.v_toss_mps + 3.0;
        // Below h2 the procedure volume bounds x: slow down near its edge.
        if (h < pv.h2_m) {
          const double room = pv.HalfLengthX(h + 4.0) - x[m::kX] - 2.0;
          c.u_c = std::min(c.u_c, std::max(0.0, 0.8 * room));
        }
      }
      return c;
    };
    plan.end = [=](double, const VectorXd& x) {
      return Airspeed(x) >= spec.v_toss_mps && SinkRate(x) < 0.0;
    };
    plan.max_duration_s = 40.0;
    return plan;
  }
  if (phase == 1) {
    // First climb segment: climb steeper than the departure surface, speed
    // ramping toward the stall speed.
    plan.name = "first_climb";
    plan.pilot = [=](double t, const VectorXd& x) {
      PilotCommand c;
      c.u_c = std::min(spec.v_toss_mps + 2.0 + 2.0 * t, 30.0);
      const double margin = Height(x) - pv.SurfaceHeight(x[m::kX]);
      c.w_c = margin < 8.0 ? -6.0 : -5.0;
      return c;
    };
    plan.end = [=](double, const VectorXd& x) {
      return Height(x) >= spec.h_climb1_m;
    };
    plan.max_duration_s = 60.0;
    return plan;
  }
  const double v4 = spec.v_fto_mps + 1.5;
  // Turn radius at the bank limit (minus a margin for the controller).
  const double radius = v4 * v4 / (g * std::tan(spec.max_bank_rad - 0.04));
  const Eigen::Vector3d wp = spec.waypoint_n;
  // Lateral offset so that the turn ends on the waypoint's track with 60 m
  // of straight flight, when the radius alone would overshoot it.
  const double y_offset = std::min(0.0, wp.y() - radius - 60.0);
  const double x_turn = wp.x() - radius;
  if (phase == 2) {
    // Second climb segment: accelerate to V_FTO and climb at the rate that
    // reaches h_climb2 before the turn point; pitch with the flight path.
    const double dist = std::max(200.0, x_turn - 250.0 - x_start[m::kX]);
    const double dh = spec.h_climb2_m + 2.0 - Height(x_start);
    const double v_avg = 0.5 * (Airspeed(x_start) + v4);
    const double climb = std::clamp(dh * v_avg / dist, 2.0, kMaxClimb);
    plan.name = "second_climb";
    plan.pilot = [=](double, const VectorXd& x) {
      PilotCommand c;
      c.u_c = v4;
      // Thrust-borne until the wing flies (no pitch, moderate climb); then
      // the planned climb, pitched with the flight path.
      const double u = Airspeed(x);
      const bool wing_borne = u > kWingBorne;
      const double w = wing_borne ? climb : std::min(climb, 5.0);
      // Tapered toward the target height, so that the turn starts without
      // a sharp push-over (w_b stays inside the envelope).
      c.w_c =
          -std::clamp(0.2 * (spec.h_climb2_m + 2.0 - Height(x)) + 0.5, 0.5, w);
      if (wing_borne) c.theta_rad = std::min(std::atan2(-c.w_c, u), kMaxPitch);
      // Conversion: from the thrust-borne trim at the conversion speed,
      // tilt down on the schedule to the wing-borne incidence.
      // Conversion: from the conversion speed on, the tilt follows the
      // level-trim schedule (thrust-borne, then wing-borne) until the wing
      // flies; the acceleration is moderated meanwhile so that the tilt,
      // moved at the conversion rate, keeps up with the airspeed.
      if (u > kConversionSpeed - 2.0 && !wing_borne) {
        c.tilt_on_schedule = true;
        c.u_c = std::min(v4, u + 4.0);
      }
      // Lateral offset only once wing-borne (the conversion is flown
      // straight).
      if (wing_borne) {
        c.yaw_rate = TrackYawRate(0.0, y_offset - x[m::kY], x[m::kPsi]);
      }
      return c;
    };
    plan.end = [=](double, const VectorXd& x) {
      return Height(x) >= spec.h_climb2_m && Airspeed(x) >= spec.v_fto_mps;
    };
    plan.max_duration_s = 150.0;
    return plan;
  }
  // Phase 3: fly to the turn point, turn at the bank limit, then track the
  // waypoint's line at a slight climb.
  const double rate = v4 / radius;
  const double heading = spec.waypoint_heading_rad;
  plan.name = "turn";
  plan.roll_limit_rad = spec.max_bank_rad;
  plan.pilot = [=](double, const VectorXd& x) {
    PilotCommand c;
    c.u_c = v4;
    const double dh = -wp.z() - Height(x);
    c.w_c = -std::clamp(0.1 * dh, 0.2, 3.0);
    const double u = std::max(Airspeed(x), 10.0);
    c.theta_rad = std::atan2(-c.w_c, u);
    const double psi = x[m::kPsi];
    if (x[m::kX] >= x_turn - v4 * 1.0 || psi > 0.05) {
      // Turn at the planned rate, then steer onto the waypoint's track.
      c.yaw_rate = psi < heading - 0.2
                       ? rate
                       : TrackYawRate(heading, x[m::kX] - wp.x(), psi);
    } else {
      c.yaw_rate = TrackYawRate(0.0, y_offset - x[m::kY], psi);
    }
    return c;
  };
  plan.end = [=](double, const VectorXd& x) { return x[m::kY] >= wp.y(); };
  plan.max_duration_s = 120.0;
  return plan;
}

PhasePlan LandingPhasePlan(int phase, const missions::VtolLandingSpec& spec,
                           const VectorXd& x_start) {
  const missions::VtolProcedureVolume& pv = spec.volume;
  PhasePlan plan;
  // Stay 10 m above the approach surface.
  const double margin = 10.0;
  if (phase == 0) {
    // Steep approach (a tilt-wing cannot shed speed and height together in
    // wing-borne flight: the clean wing at the rotor thrust floor
    // decelerates at about 0.7 m/s^2 level, less when descending):
    // 1. wing-borne deceleration to the conversion speed, level;
    // 2. conversion held at that speed until the wing has tilted up (the
    //    trim schedule then prefers the high-power thrust-borne trim);
    // 3. thrust-borne deceleration on a distance profile to a point short
    //    of the pad, descending once slow, at up to the sink limit, to the
    //    LDP height above the approach surface.
    const double x_hold = -0.5 * pv.HalfLengthX(spec.h_ldp_m) - pv.d_m;
    const double v_conv = kConversionSpeed;
    const double a_dec = 1.0;
    const double sink_max = std::min(5.0, spec.max_sink_mps + 1.0);
    plan.name = "approach";
    plan.pilot = [=](double, const VectorXd& x) {
      PilotCommand c;
      // Signed: an approach that overshoots the hold point flies back.
      const double togo = x_hold - x[m::kX];
      const double profile =
          std::copysign(std::sqrt(2.0 * a_dec * std::abs(togo)), togo);
      const bool converted = x[m::kActuator0 + m::kTilt] > kConvertedTilt;
      c.u_c = converted ? std::min(profile, v_conv)
                        : std::clamp(profile, v_conv, spec.start_speed_mps);
      if (!converted && Airspeed(x) < v_conv + 1.0) {
        c.tilt_target_rad = kConvertedTilt + 0.05;
      }
      const double v = Airspeed(x);
      const double h = Height(x);
      const double floor_h =
          std::max(spec.h_ldp_m - 1.0, pv.SurfaceHeight(x[m::kX]) + margin);
      // Descend only when thrust-borne and slow (the wing-borne descent
      // costs the deceleration); slow down the sink near the floor.
      const double want = std::clamp(0.25 * (h - floor_h), 0.0, sink_max);
      c.w_c = converted && v < 22.0 ? want : 0.0;
      return c;
    };
    plan.end = [=](double, const VectorXd& x) {
      return Height(x) <= spec.h_ldp_m && Airspeed(x) <= spec.v_ref_mps;
    };
    plan.max_duration_s = 150.0;
    return plan;
  }
  // Phase 1: decelerate to a hover over the pad above the approach surface,
  // then descend vertically inside the procedure volume, slowing near the
  // ground.
  plan.name = "landing";
  plan.pilot = [=](double, const VectorXd& x) {
    PilotCommand c;
    const double dx = -x[m::kX];
    const double s = dx > 0 ? 1.0 : -1.0;
    c.u_c = s * std::min(spec.v_ref_mps, std::sqrt(2.0 * 0.8 * std::abs(dx)));
    const double h = Height(x);
    double h_floor = pv.SurfaceHeight(x[m::kX]) + 8.0;
    if (std::abs(x[m::kX]) < 0.5 * pv.HalfLengthX(0.0)) h_floor = 0.0;
    const double sink =
        std::clamp(0.35 * h + 0.3, 0.3, spec.max_sink_mps - 1.0);
    c.w_c = h > h_floor ? sink : std::clamp(0.3 * (h - h_floor), -2.0, 0.0);
    c.v_c = std::clamp(-0.3 * x[m::kY], -1.0, 1.0);
    return c;
  };
  plan.end = [=](double, const VectorXd& x) { return Height(x) <= 0.02; };
  plan.max_duration_s = 150.0;
  return plan;
}

namespace {

template <class PlanFn>
std::vector<FlightRecord> FlyAll(const m::TiltwingModel& model, int phases,
                                 VectorXd x, PlanFn plan_fn,
                                 const FlightSimOptions& options) {
  std::vector<FlightRecord> out;
  double t0 = 0.0;
  for (int p = 0; p < phases; ++p) {
    const PhasePlan plan = plan_fn(p, x);
    FlightSimOptions o = options;
    o.max_duration_s = plan.max_duration_s;
    o.indi.roll_limit_rad = plan.roll_limit_rad;
    o.indi.thrust_margin_n = plan.thrust_margin_n;
    out.push_back(FlyPhase(model, x, plan.pilot, plan.end, o, t0));
    if (out.back().status != FlightStatus::kReachedEnd) break;
    x = out.back().final_state();
    t0 = out.back().t[out.back().num_samples() - 1];
  }
  return out;
}

}  // namespace

std::vector<FlightRecord> FlyTakeoff(const m::TiltwingModel& model,
                                     const missions::VtolTakeoffSpec& spec,
                                     const FlightSimOptions& options) {
  return FlyAll(
      model, 4, TakeoffInitialState(model),
      [&](int p, const VectorXd& x) { return TakeoffPhasePlan(p, spec, x); },
      options);
}

std::vector<FlightRecord> FlyLanding(const m::TiltwingModel& model,
                                     const missions::VtolLandingSpec& spec,
                                     const FlightSimOptions& options) {
  return FlyAll(
      model, 2, LandingInitialState(model, spec),
      [&](int p, const VectorXd& x) { return LandingPhasePlan(p, spec, x); },
      options);
}

}  // namespace vertiplan::guess
