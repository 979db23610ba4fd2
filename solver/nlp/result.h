#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "solver/nlp/status.h"
#include "solver/transcription/collocation_solution.h"

namespace vertiplan::nlp {

struct IterationRecord {
  int iteration = 0;
  double objective = 0.0;
  double primal_infeasibility = 0.0;
  double dual_infeasibility = 0.0;
  double barrier = 0.0;
  bool restoration = false;
};

struct Timings {
  double setup_seconds = -1.0;  // transcription, sparsity
  double solve_seconds = -1.0;  // inside Ipopt, including evaluations
  double total_seconds = -1.0;
};

// One NLP solve. Starts from sentinels so a report of a solve that never ran
// says so.
struct Result {
  Status status = Status::kNotRun;
  std::string message;
  double objective = std::numeric_limits<double>::quiet_NaN();
  int iterations = -1;
  double primal_infeasibility =
      std::numeric_limits<double>::quiet_NaN();  // max |g| violation
  std::vector<IterationRecord> history;
  Timings timings;
  int num_variables = 0, num_constraints = 0, jacobian_nnz = 0, hessian_nnz = 0;
  transcription::CollocationSolution solution;
  // The primal-dual point, for a warm start of the same NLP. lambda: the
  // collocation's rows; lambda_interpolant:
  // Settings::bound_control_interpolant's.
  Eigen::VectorXd x, lambda, z_lower, z_upper, lambda_interpolant;

  bool is_solved() const { return IsSolved(status); }
};

}  // namespace vertiplan::nlp
