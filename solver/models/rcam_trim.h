#pragma once

#include <Eigen/Dense>
#include <string>

#include "solver/models/rcam.h"

namespace vertiplan::models {

// Wings-level steady flight of the RCAM at airspeed V and flight-path angle
// gamma (beta = p = q = r = 0, theta = alpha + gamma, eta_T = delta_T).
struct RcamTrim {
  bool converged = false;
  double alpha = 0.0, elevator = 0.0, throttle = 0.0;  // rad, rad, delta_T
  double max_residual = 0.0;  // max |xdot| of the velocity/rate rows
  int iterations = 0;
  Eigen::VectorXd x, u;  // the trimmed state (at the origin, psi = 0) and input
};

// Newton on (udot, wdot, qdot) = 0 with a forward-difference Jacobian.
RcamTrim TrimWingsLevel(const Rcam& model, double airspeed_mps,
                        double gamma_rad);

}  // namespace vertiplan::models
