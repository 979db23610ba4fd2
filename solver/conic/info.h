#pragma once

#include <string>

#include "solver/conic/status.h"

namespace vertiplan::conic {

struct Info {
  Status status = Status::kUnsolved;
  std::string message = "Solve() was not called.";
  int iterations = 0;
  double objective = 0.0;  // primal objective incl. constant (unscaled)
  double dual_objective = 0.0;
  double primal_residual = 0.0;  // unscaled, relative
  double dual_residual = 0.0;
  double gap = 0.0;
  double setup_time_s = 0.0;
  double solve_time_s = 0.0;
  int kkt_dim = 0;
  long kkt_nnz = 0;     // nonzeros of the KKT upper triangle
  long factor_nnz = 0;  // nonzeros of L (fill)
  std::string kkt_backend;
};

}  // namespace vertiplan::conic
