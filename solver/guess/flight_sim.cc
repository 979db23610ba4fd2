#include "solver/guess/flight_sim.h"

#include <algorithm>
#include <cmath>

namespace vertiplan::guess {

using models::kActuator0;
using models::kNumActuators;
using models::kNumTiltwingStates;

const char* ToString(FlightStatus s) {
  switch (s) {
    case FlightStatus::kReachedEnd:
      return "reached_end";
    case FlightStatus::kTimedOut:
      return "timed_out";
    case FlightStatus::kDiverged:
      return "diverged";
  }
  return "unknown";
}

std::string FlightSimOptions::Validate() const {
  if (!(max_duration_s > 0.0 && std::isfinite(max_duration_s))) {
    return "max_duration_s: must be finite and > 0";
  }
  return indi.Validate();
}

FlightRecord FlyPhase(const models::TiltwingModel& model,
                      const Eigen::VectorXd& x0, const PilotLaw& pilot,
                      const EndCondition& end, const FlightSimOptions& options,
                      double t0) {
  const double dt = options.indi.dt_s;
  const int max_steps =
      static_cast<int>(std::ceil(options.max_duration_s / dt));
  IndiController ctl(model, options.indi);
  ctl.Reset(x0);
  const auto& lim = options.indi.limits;
  double rate_max[kNumActuators], tau[kNumActuators];
  for (int i = 0; i < 4; ++i) {
    rate_max[i] = lim.omega_rate_max;
    tau[i] = options.indi.tau_motor_s;
  }
  rate_max[models::kTilt] = lim.tilt_rate_max;
  tau[models::kTilt] = options.indi.tau_tilt_s;
  for (int i : {models::kAileron, models::kElevator}) {
    rate_max[i] = lim.flap_rate_max;
    tau[i] = options.indi.tau_flap_s;
  }
  const double inv_m = 1.0 / model.parameters().mass_kg;

  std::vector<double> ts;
  std::vector<Eigen::VectorXd> xs, us;
  std::vector<Eigen::Vector3d> cmds, refs;
  std::vector<double> power;
  Eigen::VectorXd x = x0;
  Eigen::VectorXd rate = Eigen::VectorXd::Zero(kNumActuators);
  Eigen::VectorXd k1(kNumTiltwingStates), k2(kNumTiltwingStates),
      k3(kNumTiltwingStates), k4(kNumTiltwingStates);
  const Eigen::VectorXd no_p(0);
  FlightRecord rec;
  rec.status = FlightStatus::kTimedOut;
  for (int step = 0; step <= max_steps; ++step) {
    const double t = step * dt;
    const PilotCommand cmd = pilot(t, x);
    // Measurement: specific force and angular acceleration of the plant.
    model.Evaluate(x, rate, no_p, k1);
    const models::TiltwingLoads<double> loads = model.Loads<double>(x, rate);
    Eigen::Matrix<double, 5, 1> y0;
    y0 << loads.force.x * inv_m, loads.force.z * inv_m, k1[models::kP],
        k1[models::kQ], k1[models::kR];
    const auto ucmd = ctl.Step(x, y0, cmd);
    for (int i = 0; i < kNumActuators; ++i) {
      rate[i] = std::clamp((ucmd[i] - x[kActuator0 + i]) / tau[i], -rate_max[i],
                           rate_max[i]);
    }
    ts.push_back(t0 + t);
    xs.push_back(x);
    us.push_back(rate);
    cmds.emplace_back(cmd.u_c, cmd.v_c, cmd.w_c);
    refs.push_back(ctl.velocity_reference());
    power.push_back(model.Loads<double>(x, rate).electric_power);
    if (!x.allFinite() || std::abs(x[models::kPhi]) > 1.05 ||
        std::abs(x[models::kTheta]) > 1.05) {
      rec.status = FlightStatus::kDiverged;
      break;
    }
    if (step > 0 && end(t, x)) {
      rec.status = FlightStatus::kReachedEnd;
      break;
    }
    if (step == max_steps) break;
    model.Evaluate(x, rate, no_p, k1);
    model.Evaluate(x + 0.5 * dt * k1, rate, no_p, k2);
    model.Evaluate(x + 0.5 * dt * k2, rate, no_p, k3);
    model.Evaluate(x + dt * k3, rate, no_p, k4);
    x += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const int n = static_cast<int>(ts.size());
  rec.t.resize(n);
  rec.x.resize(kNumTiltwingStates, n);
  rec.u.resize(kNumActuators, n);
  rec.command.resize(3, n);
  rec.reference.resize(3, n);
  rec.electric_power_w.resize(n);
  for (int k = 0; k < n; ++k) {
    rec.t[k] = ts[k];
    rec.x.col(k) = xs[k];
    rec.u.col(k) = us[k];
    rec.command.col(k) = cmds[k];
    rec.reference.col(k) = refs[k];
    rec.electric_power_w[k] = power[k];
    if (k > 0) rec.energy_j += 0.5 * (power[k] + power[k - 1]) * dt;
  }
  rec.saturated_steps = ctl.saturated_steps();
  return rec;
}

ocp::PhaseTrajectory Resample(const FlightRecord& record, int nodes) {
  ocp::PhaseTrajectory src;
  src.t = record.t;
  src.x = record.x;
  src.u = record.u;
  ocp::PhaseTrajectory out;
  nodes = std::max(nodes, 2);
  out.t.resize(nodes);
  out.x.resize(record.x.rows(), nodes);
  out.u.resize(record.u.rows(), nodes);
  const double t0 = src.start_time(), tf = src.end_time();
  for (int k = 0; k < nodes; ++k) {
    const double t = t0 + (tf - t0) * k / (nodes - 1);
    out.t[k] = t;
    src.StateAt(t, out.x.col(k));
    src.ControlAt(t, ocp::ControlInterpolation::kPiecewiseLinear, out.u.col(k));
  }
  return out;
}

}  // namespace vertiplan::guess
