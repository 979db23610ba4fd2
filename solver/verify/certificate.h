#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "solver/ocp/multi_phase_problem.h"
#include "solver/ocp/trajectory.h"
#include "solver/verify/rk45.h"

namespace vertiplan::verify {

struct VerifyOptions {
  Rk45Options integrator;
  int samples_per_interval = 8;  // dense grid: points per node interval
  // Pass thresholds: per state on |x_flown(t_f) - x_target| at the end of the
  // last phase (empty: not judged), and on the relative bound violation.
  Eigen::VectorXd terminal_tolerance;
  double bound_tolerance_rel = 1e-6;

  std::string Validate() const;
};

// Independent of the transcription: the nonlinear dynamics are re-integrated
// from the initial state with the trajectory's controls (interpolated as the
// trajectory says), phase after phase, and every convex path constraint and
// box bound is checked on a dense time grid of the flown states and controls.
struct Certificate {
  bool passed = false;
  std::string message = "not verified";
  // Flown minus target at the end of the last phase (target: the fixed
  // boundary value, else the trajectory's last node). Per state.
  Eigen::VectorXd terminal_error;
  // Largest |flown - planned| over all nodes, per state.
  Eigen::VectorXd max_node_deviation;
  // Largest violation of a bound or path constraint divided by its scale
  // (the bound's magnitude or the variable's scale, whichever is larger), and
  // which constraint it was ("phase/name").
  double max_bound_violation_rel = 0.0;
  std::string worst_constraint;
  double max_bound_violation_planned_rel = 0.0;  // same on the plan itself
  int dense_points = 0;
  Rk45Stats integrator;
};

Certificate Verify(const ocp::MultiPhaseProblem& problem,
                   const ocp::Trajectory& trajectory,
                   const VerifyOptions& options);

}  // namespace vertiplan::verify
