#pragma once

#include <string>

#include "solver/conic/problem.h"

namespace vertiplan::conic::bench {

// Solves the same QP/SOCP with Ipopt as a smooth NLP (baseline and
// cross-check): each cone block s = h - G x in Q^k becomes the two
// constraints s_0 >= 0 and s_0^2 - ||s_1||^2 >= 0; exact Hessians.
struct IpoptResult {
  bool ok = false;        // Ipopt reported Solve_Succeeded / acceptable
  std::string status;     // Ipopt's ApplicationReturnStatus name
  double objective = 0.0;  // incl. the constant
  int iterations = 0;
  double solve_time_s = 0.0;  // wall time of OptimizeTNLP
  Eigen::VectorXd x;
};

struct IpoptOptions {
  double tol = 1e-8;
  int max_iterations = 3000;
  int print_level = 0;
};

IpoptResult SolveWithIpopt(const Problem& problem,
                           const IpoptOptions& options = IpoptOptions());

}  // namespace vertiplan::conic::bench
