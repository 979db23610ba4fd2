#pragma once

#include <Eigen/Dense>
#include <functional>

namespace vertiplan::verify {

// Adaptive Dormand-Prince 5(4) with error control per component:
// |err_i| <= atol_i + rtol |x_i|.
struct Rk45Options {
  double rtol = 1e-11;
  Eigen::VectorXd atol;  // per state; empty: 1e-11
  double initial_step = 1e-2;
  int max_steps = 1000000;
};

struct Rk45Stats {
  int steps = 0;
  int rejected = 0;
  int evaluations = 0;
  bool ok = true;  // false: max_steps hit or step underflow
};

using Rhs = std::function<void(double t, const Eigen::VectorXd& x,
                               Eigen::VectorXd& xdot)>;

// Integrates x from t0 to t1 in place; h carries the step size between
// calls (pass the last one back to continue efficiently).
void IntegrateRk45(const Rhs& rhs, double t0, double t1, Eigen::VectorXd& x,
                   double& h, const Rk45Options& options, Rk45Stats* stats);

}  // namespace vertiplan::verify
