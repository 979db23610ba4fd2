#pragma once

#include <Eigen/Dense>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "solver/models/tiltwing.h"

namespace vertiplan::guess {

// Pilot command of the paper's INDI: velocity in the control frame (C = N
// rotated by the heading psi: u_c forward, v_c right, w_c down, all
// horizontal/vertical) and a yaw rate; theta_rad is the pitch command
// (0 in thrust-borne flight, about the flight-path angle in wing-borne).
struct PilotCommand {
  double u_c = 0.0, v_c = 0.0, w_c = 0.0;  // m/s
  double yaw_rate = 0.0;                   // rad/s
  double theta_rad = 0.0;
  // Conversion schedule: when finite, the wing tilt is driven toward this
  // angle at IndiOptions::conversion_tilt_rate instead of being allocated
  // (the rotors and flaps keep the moments and f_z; f_x, lowest priority,
  // takes what is left). Used through the stall band, where the allocation's
  // local model cannot find the way from one trim branch to the other.
  double tilt_target_rad = std::numeric_limits<double>::quiet_NaN();
  // Same, toward the level-trim schedule's tilt at the current airspeed
  // (overrides tilt_target_rad).
  bool tilt_on_schedule = false;
};

// Gains and limits of the cascaded INDI (docs/tiltwing.md, "INDI").
struct IndiOptions {
  double dt_s = 0.01;
  double tau_velocity_hover_s = 1.5;  // reference model, below 20 m/s
  double tau_velocity_wing_s = 3.0;   // reference model, above 20 m/s
  double accel_limit_mps2 = 0.3 * 9.81;
  double jerk_limit_mps3 = 1.0;
  double attitude_omega_n = 2.5;  // rad/s, phi and theta reference
  double attitude_zeta = 0.9;
  double attitude_rate_limit = 15.0 * M_PI / 180.0;
  double yaw_rate_tau_s = 1.0;
  // Bank from lateral force (thrust-borne) blends into bank from the
  // commanded turn rate (wing-borne) between these airspeeds.
  double coordination_start_mps = 38.0;
  double coordination_full_mps = 46.0;
  std::array<double, 3> k_velocity = {0.8, 0.8, 1.2};  // 1/s
  double k_integral_ratio = 0.1;
  std::array<double, 3> k_attitude = {3.0, 3.0, 1.5};  // 1/s
  std::array<double, 3> k_rate = {8.0, 8.0, 4.0};      // 1/s
  double roll_limit_rad = 15.0 * M_PI / 180.0;
  // H(s) on y0 and u0. Off by default: the simulated measurements are
  // noise-free, and its lag costs the transition its stability margin.
  bool filter_measurements = false;
  double filter_omega = 40.0;
  double filter_zeta = 0.7;
  double null_space_gain = 0.05;  // per step, toward the trim schedule
  double thrust_margin_n = 10.0;  // rotor floor: T >= T_min + margin
  int allocation_passes = 7;
  // Allocation: weighted least squares with channel priorities (active set,
  // Haerkegaard 2002; the spec's alternative to the redistributed pseudo-
  // inverse). When the actuators cannot meet every channel, the moments
  // keep priority over f_z, and f_z over f_x, so that a rotor thrust floor
  // (no deceleration left) or the stall band cost speed tracking first and
  // attitude last. Weights on [f_x, f_z, pdot, qdot, rdot] (per m/s^2 and
  // per rad/s^2); actuator secondary weight relative to the primary.
  enum class Allocation { kWeightedLeastSquares, kRedistributedPseudoInverse };
  Allocation allocation = Allocation::kWeightedLeastSquares;
  std::array<double, 5> channel_weight = {1.0, 3.0, 30.0, 30.0, 10.0};
  double secondary_weight = 1e-4;
  double conversion_tilt_rate = 6.0 * M_PI / 180.0;  // rad/s
  int wls_max_iterations = 40;
  // Allocation weights W^-1: rotors by 300 rad/s, tilt by 1.57 rad made
  // tilt_penalty times dearer (the spec suggests 25; with 25 the conversion
  // saturates the elevator and departs), flaps by flap_range_rad.
  double tilt_penalty = 3.0;
  double flap_range_rad = 0.35;
  // Actuator time constants of the simulated plant (s).
  double tau_motor_s = 0.08, tau_tilt_s = 0.15, tau_flap_s = 0.05;
  models::TiltwingLimits limits;

  std::string Validate() const;
};

// Level-trim schedule u_pref(V): tilt and rotor speed against airspeed from
// the thrust-borne branch (0-30 m/s) and the wing-borne branch (36-60 m/s),
// linear in between.
class TrimSchedule {
 public:
  explicit TrimSchedule(const models::TiltwingModel& model);
  std::array<double, models::kNumActuators> At(double airspeed) const;

 private:
  std::vector<double> speed_;
  std::vector<std::array<double, models::kNumActuators>> act_;
};

// Reference models -> error controllers -> INDI on the onboard model ->
// weighted pseudo-inverse allocation with position/rate limits and a
// torque/power guard. Allocated channels: nu = [f_x, f_z, pdot, qdot, rdot];
// f_y by banking.
class IndiController {
 public:
  IndiController(const models::TiltwingModel& model,
                 const IndiOptions& options);

  // Initialises reference models and filters at state x (19).
  void Reset(const Eigen::VectorXd& x);
  // One control step: x = plant state, y0 = measured [f_x, f_z, pdot, qdot,
  // rdot]. Returns actuator position commands (7).
  std::array<double, models::kNumActuators> Step(
      const Eigen::VectorXd& x, const Eigen::Matrix<double, 5, 1>& y0,
      const PilotCommand& cmd);

  // Reference velocity in the control frame (for logging and tests).
  const Eigen::Vector3d& velocity_reference() const { return v_ref_; }
  // Number of steps on which the allocation could not meet nu.
  int saturated_steps() const { return saturated_steps_; }

 private:
  Eigen::Matrix<double, 5, models::kNumActuators> Effectiveness(
      const Eigen::VectorXd& x) const;

  const models::TiltwingModel& model_;
  IndiOptions opt_;
  TrimSchedule trim_;
  Eigen::Vector3d v_ref_, a_ref_, v_int_;
  double phi_ref_ = 0, phi_dot_ref_ = 0, theta_ref_ = 0, theta_dot_ref_ = 0;
  double psi_ref_ = 0, psi_dot_ref_ = 0;
  // Second-order filter states (value, rate) of y0 and u0.
  Eigen::Matrix<double, 12, 1> f_val_, f_dot_;
  bool filter_initialised_ = false;
  int saturated_steps_ = 0;
};

}  // namespace vertiplan::guess
