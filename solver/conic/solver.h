#pragma once

#include <functional>
#include <memory>

#include "solver/conic/info.h"
#include "solver/conic/problem.h"
#include "solver/conic/settings.h"
#include "solver/conic/solution.h"
#include "solver/conic/status.h"

namespace vertiplan::conic {

// Primal-dual interior-point solver for QPs with second-order cones.
// Setup() analyses the sparsity once; Solve() and the Update*() calls reuse
// the analysis and do not allocate.
class Solver {
 public:
  Solver();
  ~Solver();
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  // Validates settings and data, equilibrates, analyses the KKT pattern.
  // Returns kInvalidInput (with info().message) on bad input, else kUnsolved.
  Status Setup(const Problem& problem, const Settings& settings);

  Status Solve();

  // Vector updates (same sizes as at setup).
  Status UpdateLinearCost(const Eigen::VectorXd& q);
  Status UpdateEqualityRhs(const Eigen::VectorXd& b);
  Status UpdateConeRhs(const Eigen::VectorXd& h);
  // New values for P, A, G with exactly the sparsity pattern given at setup.
  Status UpdateMatrices(const SparseMatrix& P, const SparseMatrix& A,
                        const SparseMatrix& G);

  // New settings for the next Solve() without a new analysis: tolerances,
  // limits, regularisation and refinement parameters, step rule, verbosity.
  // The fields that shape the KKT system (equilibrate, equilibrate_iterations,
  // kkt_backend, soc_expansion_min_dim, eliminate_bounds, condense_socs) must
  // keep their Setup() values: kInvalidInput naming the field otherwise, and
  // the previous settings stay. Does not allocate unless max_iterations grows.
  Status UpdateSettings(const Settings& settings);

  // Starts the next Solve() (only that one) from weight * start + (1 -
  // weight) * the cold start, start being a solution of a nearby problem as
  // solution() returns it (e.g. the previous SCP subproblem's); s and z must
  // lie in the cone. weight in [0, 1); 0 cancels a pending warm start. The
  // cold start is still computed (one factorisation). Does not allocate.
  Status SetWarmStart(const Solution& start, double weight);

  // Polled once per iteration; returning true cancels (status kCancelled).
  void SetCancelCallback(std::function<bool()> should_cancel);

  const Solution& solution() const;
  const Info& info() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vertiplan::conic
