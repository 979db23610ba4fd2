#pragma once

#include <array>
#include <string>

#include "solver/models/tiltwing.h"

namespace vertiplan::models {

// Which unknowns balance the pitching moment in a level trim (theta = 0,
// straight, no rates): the elevator with all four groups at one speed
// (wing-borne branch), or front/rear differential speed with zero flaps
// (thrust-borne branch, hover included).
enum class TrimMode { kElevator, kDifferentialThrust };

struct TiltwingTrim {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;  // max |.| of (Fx/W, (Fz + W)/W, My / 1 kNm)
  std::array<double, kNumActuators> actuators{};
  double electric_power_w = 0.0;
  double front_thrust_n = 0.0;
  double rear_thrust_n = 0.0;
  double blown_alpha_rad = 0.0;  // inner front blown strip
};

// Level trim at airspeed v (body x, climb angle gamma: the velocity is
// (v cos g, 0, -v sin g) in the level body). Damped Newton from guess
// (tilt, omega_front, omega_rear or elevator), finite-difference Jacobian.
TiltwingTrim TrimTiltwing(const TiltwingModel& model, double v, TrimMode mode,
                          const std::array<double, 3>& guess,
                          double climb_angle_rad = 0.0, int max_iter = 100,
                          double tol = 1e-10);

// State vector (19) at rest-free level flight with the given actuators.
Eigen::VectorXd TrimState(double v, double climb_angle_rad,
                          const std::array<double, kNumActuators>& actuators);

}  // namespace vertiplan::models
