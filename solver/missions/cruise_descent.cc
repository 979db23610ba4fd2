#include "solver/missions/cruise_descent.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>

#include "solver/guess/ramp_hold_ramp.h"
#include "solver/ocp/running_cost.h"

namespace vertiplan::missions {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Bad(const char* field, double v, const char* rule) {
  std::ostringstream os;
  os << field << " = " << v << ": " << rule;
  return os.str();
}

}  // namespace

CruiseDescentSpec CruiseDescentSpec::Scenario1() { return {}; }

CruiseDescentSpec CruiseDescentSpec::Scenario2() {
  CruiseDescentSpec s;
  s.tod_x_m = 10000.0;
  s.descent_segments = 70;
  return s;
}

std::string CruiseDescentSpec::Validate() const {
  if (auto s = vehicle.Validate(); !s.empty()) return "vehicle." + s;
  for (auto [f, v] : {std::pair{"x_max_m", x_max_m},
                      {"z_max_m", z_max_m},
                      {"v_max_mps", v_max_mps},
                      {"thrust_max_n", thrust_max_n},
                      {"rta_s", rta_s}}) {
    if (!(std::isfinite(v) && v > 0.0)) return Bad(f, v, "must be > 0");
  }
  if (!(pitch_max_deg > 0.0 && pitch_max_deg < 90.0)) {
    return Bad("pitch_max_deg", pitch_max_deg, "must be in (0, 90)");
  }
  if (cruise_segments < 2 || descent_segments < 2) {
    return Bad("cruise_segments/descent_segments",
               std::min(cruise_segments, descent_segments), "must be >= 2");
  }
  const char* names[4] = {"x", "z", "Vx", "Vz"};
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(initial_state[i]) || !std::isfinite(final_state[i])) {
      return std::string("initial_state/final_state.") + names[i] +
             ": must be finite";
    }
  }
  auto in_box = [&](double x, double z) {
    return x >= 0.0 && x <= x_max_m && z >= 0.0 && z <= z_max_m;
  };
  if (!in_box(initial_state[0], initial_state[1])) {
    return "initial_state: position outside [0, x_max] x [0, z_max]";
  }
  if (!in_box(final_state[0], final_state[1])) {
    return "final_state: position outside [0, x_max] x [0, z_max]";
  }
  if (!in_box(tod_x_m, tod_z_m)) {
    return "tod: position outside [0, x_max] x [0, z_max]";
  }
  if (std::hypot(initial_state[2], initial_state[3]) > v_max_mps ||
      std::hypot(final_state[2], final_state[3]) > v_max_mps) {
    return "initial_state/final_state: speed above v_max_mps";
  }
  if (thrust_max_n * std::cos(pitch_max_deg * std::numbers::pi / 180.0) <=
      vehicle.mass_kg * vehicle.gravity_mps2) {
    return Bad("thrust_max_n", thrust_max_n,
               "must exceed the weight m g / cos(pitch_max) to hover");
  }
  const double d1 =
      std::hypot(tod_x_m - initial_state[0], tod_z_m - initial_state[1]);
  const double d2 =
      std::hypot(final_state[0] - tod_x_m, final_state[1] - tod_z_m);
  if (d1 <= 0.0 || d2 <= 0.0) {
    return "tod: must differ from the initial and the final position";
  }
  if ((d1 + d2) / rta_s > v_max_mps) {
    return Bad("rta_s", rta_s, "too short: mean speed would exceed v_max");
  }
  return "";
}

CruiseDescentSetup BuildCruiseDescent(const CruiseDescentSpec& spec) {
  const bool relaxed = spec.convexification == Convexification::kRelaxed;
  const int nu = relaxed ? 3 : 2;
  auto model = std::make_shared<models::Ehang184>(spec.vehicle, relaxed);
  const double weight = spec.vehicle.mass_kg * spec.vehicle.gravity_mps2;
  const double tmax = spec.thrust_max_n;
  const double tan_max = std::tan(spec.pitch_max_deg * std::numbers::pi / 180);

  // Guessed durations (the paper: "based on the flight distance and the
  // steady-state airspeed"): cruise at the initial speed v0, then slow
  // to the transition speed at kGuessAccel; the descent takes the rest.
  const double v0 =
      std::max(std::hypot(spec.initial_state[2], spec.initial_state[3]), 1.0);
  const double d1 = std::hypot(spec.tod_x_m - spec.initial_state[0],
                               spec.tod_z_m - spec.initial_state[1]);
  const double vt = spec.final_state[0] > spec.tod_x_m ? v0 : 0.0;
  constexpr double kGuessAccel = 0.5;  // m/s^2
  double sigma1 = (d1 + v0 * (v0 - vt) / (2.0 * kGuessAccel)) / v0;
  sigma1 = std::clamp(sigma1, 0.02 * spec.rta_s, 0.98 * spec.rta_s);
  const double sigma2 = spec.rta_s - sigma1;

  // Running cost: ½ u3 (Problem 4) or ½ (u1^2 + u2^2) (Problem 5).
  ocp::QuadraticForm q;
  q.W = Eigen::MatrixXd::Zero(4 + nu, 4 + nu);
  q.w = Eigen::VectorXd::Zero(4 + nu);
  if (relaxed) {
    q.w[6] = 0.5;
  } else {
    q.W(4, 4) = q.W(5, 5) = 1.0;
  }
  auto cost = std::make_shared<ocp::QuadraticRunningCost>(q);

  CruiseDescentSetup out;
  ocp::MultiPhaseProblem& prob = out.problem;
  prob.name = "cruise_descent";
  for (int p = 0; p < 2; ++p) {
    ocp::Phase ph;
    ph.name = p == 0 ? "cruise" : "descent";
    ph.model = model;
    ph.parameters = Eigen::VectorXd(0);
    ph.duration = ocp::Duration::Free(1e-3 * spec.rta_s, spec.rta_s,
                                      p == 0 ? sigma1 : sigma2);
    // (9)-(11): box on position, speed bounds as box plus a cone.
    ph.state_lower =
        Eigen::Vector4d(0.0, 0.0, -spec.v_max_mps, -spec.v_max_mps);
    ph.state_upper = Eigen::Vector4d(spec.x_max_m, spec.z_max_m, spec.v_max_mps,
                                     spec.v_max_mps);
    // (12)-(13), (25)-(26): thrust components; u2 >= 0 follows from |theta|
    // < 90 deg.
    ph.control_lower = Eigen::VectorXd::Zero(nu);
    ph.control_upper = Eigen::VectorXd::Constant(nu, tmax);
    ph.control_lower[0] = -tmax;
    if (relaxed) ph.control_upper[2] = tmax * tmax;
    ocp::LinearPathConstraint pitch;
    pitch.name = "pitch";
    pitch.Cx = Eigen::MatrixXd::Zero(2, 4);
    pitch.Cu = Eigen::MatrixXd::Zero(2, nu);
    pitch.Cu(0, 0) = 1.0;  // u1 - tan u2 <= 0
    pitch.Cu(0, 1) = -tan_max;
    pitch.Cu(1, 0) = -1.0;  // -u1 - tan u2 <= 0
    pitch.Cu(1, 1) = -tan_max;
    pitch.lower = Eigen::Vector2d::Constant(-kInf);
    pitch.upper = Eigen::Vector2d::Zero();
    ph.linear_constraints.push_back(pitch);
    ocp::SocPathConstraint speed;
    speed.name = "speed";
    speed.Ax = Eigen::MatrixXd::Zero(2, 4);
    speed.Ax(0, 2) = speed.Ax(1, 3) = 1.0;
    speed.Au = Eigen::MatrixXd::Zero(2, nu);
    speed.a = Eigen::Vector2d::Zero();
    speed.cx = Eigen::VectorXd::Zero(4);
    speed.cu = Eigen::VectorXd::Zero(nu);
    speed.d = spec.v_max_mps;
    ph.soc_constraints.push_back(speed);
    ocp::SocPathConstraint thrust;
    thrust.Ax = Eigen::MatrixXd::Zero(3, 4);
    thrust.Au = Eigen::MatrixXd::Zero(3, nu);
    thrust.cx = Eigen::VectorXd::Zero(4);
    thrust.cu = Eigen::VectorXd::Zero(nu);
    if (relaxed) {
      // (27) u1^2 + u2^2 <= u3 written, with a = m g, as
      // ||(u1/a, u2/a, (u3/a^2 - 1)/2)|| <= (u3/a^2 + 1)/2.
      thrust.name = "relaxation";
      thrust.Au(0, 0) = thrust.Au(1, 1) = 1.0 / weight;
      thrust.Au(2, 2) = 0.5 / (weight * weight);
      thrust.a = Eigen::Vector3d(0.0, 0.0, -0.5);
      thrust.cu[2] = 0.5 / (weight * weight);
      thrust.d = 0.5;
    } else {
      // (49) ||(u1, u2)|| <= Tmax.
      thrust.name = "thrust";
      thrust.Ax.resize(2, 4);
      thrust.Ax.setZero();
      thrust.Au.resize(2, nu);
      thrust.Au.setZero();
      thrust.Au(0, 0) = thrust.Au(1, 1) = 1.0;
      thrust.a = Eigen::Vector2d::Zero();
      thrust.d = tmax;
    }
    ph.soc_constraints.push_back(thrust);
    ph.running_cost = cost;
    ph.state_scale = Eigen::Vector4d(1000.0, 100.0, 10.0, 10.0);
    ph.control_scale = Eigen::VectorXd::Constant(nu, weight);
    if (relaxed) ph.control_scale[2] = weight * weight;
    ph.duration_scale = 100.0;
    if (p == 0) {
      ph.initial = ocp::BoundaryCondition::Fixed(spec.initial_state);
      ph.final = ocp::BoundaryCondition::Free(4);
      ph.final.lower[0] = ph.final.upper[0] = spec.tod_x_m;
      ph.final.lower[1] = ph.final.upper[1] = spec.tod_z_m;
    } else {
      ph.initial = ocp::BoundaryCondition::Free(4);
      ph.final = ocp::BoundaryCondition::Fixed(spec.final_state);
    }
    prob.phases.push_back(std::move(ph));
  }
  prob.linkages.push_back({0, 1, {0, 1, 2, 3}});
  prob.duration_constraints.push_back(
      {"required_time_of_arrival", {1.0, 1.0}, spec.rta_s, spec.rta_s});

  out.mesh = transcription::Mesh::Uniform(
      {spec.cruise_segments, spec.descent_segments});

  // Ramp-hold-ramp velocities between the phase ends, positions their
  // integral (a straight-line state interpolation is kinematically
  // inconsistent and makes the first subproblem infeasible under the paper's
  // 5 m / 3 m/s box). At the top of descent: the descent's mean horizontal
  // speed, no vertical speed.
  const Eigen::Vector4d tod(spec.tod_x_m, spec.tod_z_m, vt, 0.0);
  Eigen::VectorXd hover = Eigen::VectorXd::Zero(nu);
  hover[1] = weight;
  if (relaxed) hover[2] = weight * weight;
  out.guess =
      guess::RampHoldRamp(prob,
                          {{spec.initial_state, tod, hover, sigma1},
                           {tod, spec.final_state, hover, sigma2}},
                          {spec.cruise_segments + 1, spec.descent_segments + 1},
                          {{0, 2}, {1, 3}}, kGuessAccel, 0.005);

  // Section IV: delta = [200 m, 5 m, 3 m/s, 3 m/s, 0.1 sigma_init],
  // epsilon = [0.5 m, 0.5 m, 0.3 m/s, 0.3 m/s, 0.8 s].
  for (double s : {sigma1, sigma2}) {
    out.trust_region_state.push_back(Eigen::Vector4d(200.0, 5.0, 3.0, 3.0));
    out.trust_region_duration.push_back(0.1 * s);
    out.tolerance_state.push_back(Eigen::Vector4d(0.5, 0.5, 0.3, 0.3));
    out.tolerance_duration.push_back(0.8);
  }
  return out;
}

double RelaxationGap(const ocp::Trajectory& trajectory, double thrust_max_n) {
  double gap = 0.0;
  for (const ocp::PhaseTrajectory& ph : trajectory.phases) {
    if (ph.u.rows() < 3) return 0.0;
    for (int k = 0; k < ph.num_nodes(); ++k) {
      const double g =
          ph.u(2, k) - ph.u(0, k) * ph.u(0, k) - ph.u(1, k) * ph.u(1, k);
      gap = std::max(gap, g / (thrust_max_n * thrust_max_n));
    }
  }
  return gap;
}

}  // namespace vertiplan::missions
