#pragma once

#include <Eigen/Dense>
#include <limits>

namespace vertiplan::ocp {

// Per-state range at a phase end; lower == upper fixes the state, infinite
// bounds leave it free.
struct BoundaryCondition {
  Eigen::VectorXd lower, upper;

  static BoundaryCondition Fixed(const Eigen::VectorXd& value) {
    return {value, value};
  }
  static BoundaryCondition Free(int n) {
    const double inf = std::numeric_limits<double>::infinity();
    return {Eigen::VectorXd::Constant(n, -inf),
            Eigen::VectorXd::Constant(n, inf)};
  }
  bool is_fixed(int i) const { return lower[i] == upper[i]; }
};

}  // namespace vertiplan::ocp
