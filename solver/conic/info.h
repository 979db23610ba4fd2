#pragma once

#include <string>
#include <vector>

#include "solver/conic/status.h"

namespace vertiplan::conic {

// One interior-point iteration, recorded before its step is taken.
struct IterationRecord {
  int iteration = 0;
  double primal_objective = 0.0;  // unscaled, incl. constant
  double primal_residual = 0.0;
  double dual_residual = 0.0;
  double gap = 0.0;             // |primal - dual objective|
  double mu = 0.0;              // duality measure (scaled problem)
  double kappa_over_tau = 0.0;  // grows when the problem is infeasible
  double step = 0.0;            // step length taken (0 for the last record)
  double sigma = 0.0;           // centring parameter used
  int refinement_steps = 0;     // of the combined-direction solve
  int regularised_pivots = 0;   // dynamic regularisation hits
};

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
  int kkt_dim = 0;              // factored matrix (without eliminated rows)
  int kkt_eliminated_rows = 0;  // bound and condensed SOC rows not factored
  long kkt_nnz = 0;             // nonzeros of the KKT upper triangle
  long factor_nnz = 0;          // nonzeros of L (fill)
  std::string kkt_backend;
  // Timings by stage (seconds, last Solve()).
  double equilibration_time_s = 0.0;  // in Setup()
  double analysis_time_s = 0.0;       // ordering + symbolic, in Setup()
  double factor_time_s = 0.0;         // numeric LDL' factorisations
  double linear_solve_time_s = 0.0;   // triangular solves + refinement
  double kkt_residual = 0.0;          // last refinement residual (inf-norm)
  // Iteration history of the last Solve() (capacity reserved at Setup()).
  std::vector<IterationRecord> history;
};

}  // namespace vertiplan::conic
