#pragma once

#include <Eigen/Dense>
#include <string>
#include <string_view>
#include <vector>

#include "solver/conic/status.h"
#include "solver/ocp/trajectory.h"

namespace vertiplan::scp {

enum class Status {
  kNotRun,                // sentinel: no solve ran
  kConverged,             // stopping test met
  kMaxIterations,         // iteration limit; last accepted iterate returned
  kSubproblemInfeasible,  // a convex subproblem had no solution
  kSubproblemFailed,      // the conic solver failed (numerics, limits)
  kTrustRegionCollapsed,  // robust mode: radius below its minimum
  // Robust mode: the virtual control (dynamics defect / path violation)
  // could not be driven to zero; the problem as posed (e.g. the required
  // time of arrival) is most likely infeasible. The last iterate is
  // returned; the message gives the residual defect.
  kInfeasible,
  kCancelled,
  kDeadline,
  kInvalidInput,
};

std::string_view ToString(Status status);
inline bool IsConverged(Status s) { return s == Status::kConverged; }
// The problem itself (not the solver) is judged infeasible.
inline bool IsInfeasible(Status s) {
  return s == Status::kInfeasible || s == Status::kSubproblemInfeasible;
}
// A trajectory (possibly not converged) is available.
inline bool HasIterate(Status s) {
  return s != Status::kNotRun && s != Status::kInvalidInput;
}

// One subproblem of the SCP loop.
struct IterationRecord {
  int iteration = 0;
  double model_objective = 0.0;  // linearised objective (61), physical units
  double cost = 0.0;             // true cost at the candidate, physical
  double merit = 0.0;            // robust: cost/scale + weight * |defect|_1
  double virtual_control_l1 = 0.0;
  // Max scaled |nonlinear defect| (and path-row violation) at the candidate.
  double max_defect = 0.0;
  double max_dynamics_defect = 0.0;  // the defect rows alone
  double max_path_violation = 0.0;   // the transcription's path rows alone
  // Step sup |z^k - z^(k-1)| per state (max over phases) and per duration.
  Eigen::VectorXd step_state;
  Eigen::VectorXd step_duration;
  // Nodes at which the trust-region bound of each state (summed over phases)
  // and of each duration is active.
  Eigen::VectorXi trust_region_active_state;
  Eigen::VectorXi trust_region_active_duration;
  double radius_factor = 1.0;
  double rho = 0.0;  // robust: actual / predicted merit decrease
  bool accepted = true;
  double relaxation_gap = 0.0;  // mission diagnostic (0 if none)
  // Robust mode: whether the subproblem had slacks on the defects (virtual
  // control) and on the transcription's path rows (see
  // Options::virtual_control_on_demand).
  bool soft_defects = false;
  bool soft_path_rows = false;
  conic::Status subproblem_status = conic::Status::kUnsolved;
  int subproblem_iterations = 0;
  // Robust mode: the loose tolerance an inexact subproblem was stopped at
  // (Options::inexact_defect_fraction; 0: solved to the conic settings), and
  // whether a form without slacks was given up as nearly infeasible
  // (Options::nearly_infeasible_min_iterations; status then kUnsolved).
  double subproblem_tolerance = 0.0;
  bool subproblem_abandoned = false;
  double subproblem_time_s = 0.0;
  double assemble_time_s = 0.0;
  // Size of the subproblem's factored KKT matrix (its upper triangle's
  // nonzeros, and those of its LDL' factor).
  int subproblem_kkt_dim = 0;
  long subproblem_kkt_nnz = 0;
  long subproblem_factor_nnz = 0;
};

struct Timings {
  double linearize_assemble_s = 0.0;
  double conic_setup_s = 0.0;
  double conic_solve_s = 0.0;
  // Nonlinear cost/defects of candidates, and their linearisation where the
  // transcription computes both at once (Transcription::EvaluateCandidate).
  double evaluate_s = 0.0;
  double total_s = 0.0;
};

struct Result {
  Status status = Status::kNotRun;
  std::string message = "no solve ran";
  int iterations = 0;
  Eigen::VectorXd z;  // physical decision vector of the returned iterate
  ocp::Trajectory trajectory;
  double cost = 0.0;  // true (nonlinear) cost of the returned iterate
  double max_defect = 0.0;
  std::vector<IterationRecord> history;
  Timings timings;
};

}  // namespace vertiplan::scp
