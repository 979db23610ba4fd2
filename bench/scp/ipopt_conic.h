#pragma once

#include <Eigen/Dense>
#include <string>

#include "solver/conic/problem.h"

namespace vertiplan::bench {

// Solves a conic::Problem with Ipopt as a smooth NLP (the baseline of the
// SCP benchmark): each cone ||u|| <= t becomes t >= 0 and t^2 - |u|^2 >= 0.
struct IpoptConicResult {
  bool solved = false;
  std::string status;
  int iterations = 0;
  double objective = 0.0;
  Eigen::VectorXd x;
};

IpoptConicResult SolveWithIpopt(const conic::Problem& problem, double tol);

}  // namespace vertiplan::bench
