#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "solver/conic/settings.h"

namespace vertiplan::scp {

// The landing paper's discrete objective (46)-(48), physical units:
//   time_weight * sum_k s_k  (= w_t t_f)
//   + sum_k sum_i state_square_weights[i] x_k[i]^2        (w_Omega on p,q,r)
//   + sum_k sum_i control_square_weights[i] u_k[i]^2      (w_thr on eta_T)
//   + sum_k sum_i control_difference_weights[i] (u_k+1[i] - u_k[i])^2 (w_r)
// Sums run over the distinct nodes of the whole trajectory (a phase junction
// counts once). Empty vectors: no such term.
struct PtrObjective {
  double time_weight = 0.0;
  Eigen::VectorXd state_square_weights;
  Eigen::VectorXd control_square_weights;
  Eigen::VectorXd control_difference_weights;
};

// Penalised trust-region SCP with extrapolation (xPTR, Algorithm 1 of the
// landing paper) on a first-order-hold multiple-shooting discretisation.
struct PtrOptions {
  int max_iterations = 100;                 // I_max
  double virtual_control_weight = 1e2;      // w_vc, on the l1 norm (44)
  double trust_region_weight = 1.0;         // w_tr, on the squared step (45)
  double extrapolation = 1.0;               // gamma of (50); 1: plain PTR
  double tolerance_virtual_control = 1e-6;  // eps_vc on J_vc
  double tolerance_trust_region = 1e-3;     // eps_tr on J_tr
  // Beyond the paper: when the step has converged (J_tr < eps_tr) but J_vc
  // has not on two consecutive iterations, the l1 penalty is not exact (w_vc
  // is below the dynamics multipliers) and the iterates settle on an
  // infeasible stationary point; w_vc is then multiplied by this factor, up
  // to virtual_control_weight_max. 1: the paper's fixed weight.
  double virtual_control_growth = 10.0;
  double virtual_control_weight_max = 1e6;
  // Stop (status max_iterations, message "stalled") instead of growing w_vc
  // at that signature: for a first run whose failure hands over to others.
  bool stop_when_stalled = false;
  // Beyond the paper: an acceptance test on the true merit J^d + w_vc * (l1
  // of the nonlinear defects and continuous-time integrals) of the
  // (extrapolated) candidate against the subproblem's prediction. ratio <
  // acceptance_ratio: rejected, w_tr *= trust_region_growth; below
  // acceptance_ratio_good: accepted, w_tr *= sqrt(growth); above
  // acceptance_ratio_very_good: w_tr /= sqrt(growth), never below the
  // initial trust_region_weight. false: every step is taken (the paper).
  bool acceptance_test = true;
  // Beyond the paper: each phase duration may change by at most this factor
  // per iteration (sigma in [sigma_ref / r, r sigma_ref]); the linearisation
  // in sigma is only local, and a first step from the straight-line guess
  // otherwise collapses a phase to a few seconds, flown by virtual control.
  // 0: no such bound (the paper).
  double duration_step_ratio = 2.0;
  double acceptance_ratio = 0.1;
  double acceptance_ratio_good = 0.25;
  double acceptance_ratio_very_good = 0.75;
  double trust_region_growth = 4.0;
  double trust_region_weight_max = 1e6;
  // RK4 substeps per node interval; 0: re-chosen at every iteration so that
  // no substep of the reference is longer than max_substep_s.
  int substeps = 0;
  double max_substep_s = 0.5;
  // States whose box bounds must hold in continuous time (eqs. 38-43); the
  // bounds are the phase's state bounds. Empty: node-wise only.
  std::vector<int> continuous_time_states;
  PtrObjective objective;
  conic::Settings conic;

  // The paper's Algorithm 1 as published: fixed weights, every step taken,
  // no bound on the duration step (the three rules above switched off).
  void UsePaperRules() {
    virtual_control_growth = 1.0;
    acceptance_test = false;
    duration_step_ratio = 0.0;
  }

  // Empty when valid; otherwise "PtrOptions.<field> = <value>: <rule>".
  std::string Validate(int num_states, int num_controls) const;
};

}  // namespace vertiplan::scp
