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
  // RK4 substeps per node interval; 0: re-chosen at every iteration so that
  // no substep of the reference is longer than max_substep_s.
  int substeps = 0;
  double max_substep_s = 0.5;
  // States whose box bounds must hold in continuous time (eqs. 38-43); the
  // bounds are the phase's state bounds. Empty: node-wise only.
  std::vector<int> continuous_time_states;
  PtrObjective objective;
  conic::Settings conic;

  // Empty when valid; otherwise "PtrOptions.<field> = <value>: <rule>".
  std::string Validate(int num_states, int num_controls) const;
};

}  // namespace vertiplan::scp
