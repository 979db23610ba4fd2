#pragma once

#include <Eigen/Dense>
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "solver/conic/status.h"
#include "solver/ocp/multi_phase_problem.h"
#include "solver/ocp/trajectory.h"
#include "solver/scp/ptr_options.h"
#include "solver/scp/result.h"
#include "solver/transcription/mesh.h"
#include "solver/transcription/variable_layout.h"

namespace vertiplan::scp {

// One xPTR iteration.
struct PtrIteration {
  int iteration = 0;
  double objective = 0.0;        // J^d (46)-(48) at the subproblem solution
  double virtual_control = 0.0;  // J_vc (44), scaled units
  double trust_region = 0.0;     // J_tr (45), scaled units
  double total = 0.0;            // (49) = objective + w_vc J_vc + w_tr J_tr
  double virtual_control_weight = 0.0;  // w_vc of this subproblem
  double trust_region_weight = 0.0;     // w_tr of this subproblem
  // Acceptance test: true merit decrease over the decrease the subproblem
  // predicted (1 when not judged); a rejected step leaves the reference.
  double merit_ratio = 1.0;
  bool accepted = true;
  double reference_defect =
      0.0;  // max scaled |flow - next node| at the reference
  conic::Status subproblem_status = conic::Status::kUnsolved;
  int subproblem_iterations = 0;
  double discretize_time_s = 0.0;
  double subproblem_time_s = 0.0;
};

struct PtrTimings {
  double discretize_s = 0.0;  // FOH + variational integration
  double assemble_s = 0.0;
  double conic_setup_s = 0.0;
  double conic_solve_s = 0.0;
  double total_s = 0.0;
};

// Where the virtual control of the last accepted subproblem is largest:
// a dynamics row (state index `row` of interval `interval`) or, with
// `continuous_time`, a continuous-time constraint integral.
struct PtrVirtualControlPeak {
  double value = 0.0;  // |v| in scaled units
  int phase = -1, interval = -1, row = -1;
  bool continuous_time = false;
};

struct PtrResult {
  Status status = Status::kNotRun;
  std::string message = "no solve ran";
  int iterations = 0;
  Eigen::VectorXd z;  // physical decision vector (layout of VariableLayout)
  ocp::Trajectory trajectory;
  double objective = 0.0;   // J^d of the returned iterate
  double total_cost = 0.0;  // (49) of the last subproblem
  double virtual_control = 0.0;
  PtrVirtualControlPeak virtual_control_peak;
  double trust_region = 0.0;
  double max_defect = 0.0;  // max scaled |FOH flow - next node| of z
  double virtual_control_weight = 0.0;  // w_vc at the end (grown if stalled)
  double trust_region_weight = 0.0;     // w_tr at the end (acceptance test)
  int substeps = 0;  // RK4 substeps per interval of the first phase, last used
  std::vector<PtrIteration> history;
  PtrTimings timings;
};

struct PtrControl {
  std::function<bool()> should_cancel;  // polled every iteration
  std::optional<std::chrono::steady_clock::time_point> deadline;
};

// xPTR on a first-order-hold discretisation of `problem` over `mesh`, from
// the physical decision vector z0 (VariableLayout order: states and controls
// per node, then one duration per phase; s_k = sigma_p dtau_k, so a uniform
// mesh per phase is (34)-(35) by construction). Virtual controls with l1
// penalty on every dynamics row (and on the continuous-time constraint
// rows), a quadratic trust-region penalty on all scaled variables,
// extrapolation (50) except on the step that converges (its subproblem
// solution is returned), stop when J_vc < eps_vc and J_tr < eps_tr. Box bounds,
// boundary conditions, linear path constraints and duration bounds are kept
// exactly; nonconvex path constraints are linearised at the reference.
// Consecutive phases are joined by their linkages and by control
// continuity. Phase running costs and Mayer terms are not used: the
// objective is options.objective. Never throws.
PtrResult SolvePtr(const ocp::MultiPhaseProblem& problem,
                   const transcription::Mesh& mesh, const Eigen::VectorXd& z0,
                   const PtrOptions& options, const PtrControl& control = {});

// The objective J^d of options.objective at z (physical).
double PtrObjectiveValue(const ocp::MultiPhaseProblem& problem,
                         const transcription::VariableLayout& layout,
                         const transcription::Mesh& mesh,
                         const PtrObjective& objective,
                         const Eigen::VectorXd& z);

// z as a trajectory (t = t0 + cumulative sigma tau).
ocp::Trajectory PtrTrajectory(const ocp::MultiPhaseProblem& problem,
                              const transcription::VariableLayout& layout,
                              const transcription::Mesh& mesh,
                              const Eigen::VectorXd& z);

}  // namespace vertiplan::scp
