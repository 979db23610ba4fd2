#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "solver/transcription/collocation_scheme.h"

namespace vertiplan::nlp {

// Settings of one NLP solve; each maps onto an Ipopt option (named in
// brackets).
struct Settings {
  transcription::CollocationScheme scheme =
      transcription::CollocationScheme::kHermiteSimpson;
  double tolerance = 1e-8;              // [tol] scaled KKT error
  double constraint_tolerance = 1e-8;   // [constr_viol_tol] unscaled
  double acceptable_tolerance = 1e-6;   // [acceptable_tol]
  int max_iterations = 3000;            // [max_iter]
  double max_cpu_seconds = 1e6;         // [max_cpu_time]
  std::string linear_solver = "mumps";  // [linear_solver]
  std::string mu_strategy =
      "adaptive";  // [mu_strategy] "monotone" or "adaptive"
  bool user_scaling =
      true;  // [nlp_scaling_method user-scaling] from the problem's scales
  // [hessian_approximation] false: "limited-memory" (L-BFGS; no second
  // derivatives are evaluated; for models whose nested-AD Hessian is the
  // dominant cost).
  bool exact_hessian = true;
  // With exact_hessian: second derivatives by forward differences of the
  // exact first derivatives of each collocation point's Lagrangian term
  // (one Ad1 evaluation per point variable, on the lower triangle) instead
  // of nested AD (one Ad2 evaluation per point). Much cheaper for large
  // models (tilt-wing: about 20x); relative error about 1e-7.
  bool differenced_hessian = false;
  // With exact_hessian: exact second derivatives by forward-over-reverse
  // mode (one taped evaluation per point, one tangent sweep per
  // ocp::RevTape::kLanes columns) where a phase's model, running cost and path
  // constraints implement the ocp::Reverse* interfaces (tilt-wing); elsewhere,
  // and when false, as differenced_hessian says.
  bool reverse_mode_hessian = false;
  // Hermite-Simpson: keep the quadratic control interpolant inside the
  // control bounds between the collocation points too (InterpolantRows: one
  // linear row per interval and bounded control). false: the bounds hold at
  // the points only, and the interpolant may overshoot them in between.
  bool bound_control_interpolant = false;
  // Likewise the states listed as (state, control) with state' = control in
  // every phase (an actuator position and its rate): two bilinear rows per
  // interval keep the state's cubic inside the state bounds.
  std::vector<std::pair<int, int>> bound_integrator_states;
  double warm_mu_init =
      1e-4;  // [mu_init] for starts near a solution (InitialGuess)
  // [mu_init] for primal-dual warm starts (InitialGuess with multipliers).
  double warm_start_mu_init = 1e-6;
  // Primal-dual warm starts stop on the scaled KKT error (tolerance) and
  // constraint_tolerance alone: Ipopt's unscaled criteria [dual_inf_tol] 1,
  // [compl_inf_tol] 1e-4 and [acceptable_compl_inf_tol] 1e-2, in the
  // objective's own units, are lifted. For an objective of order 1e6 they ask
  // 1e-6 and 1e-10 relative, far below tolerance, and only add iterations on a
  // start near the solution. Cold starts keep them.
  bool warm_start_scaled_termination = false;
  // [mumps_pivot_order] MUMPS' fill-reducing ordering: 0 AMD, 2 AMF, 3 Scotch,
  // 4 PORD, 5 METIS (absent from this build: AMF), 6 QAMD, 7 automatic
  // (Ipopt's default). The automatic choice
  // depends on the problem's size, and on larger KKT systems it was measured
  // to make repeated runs differ from the first factorisation on (at rounding
  // level, then in the iteration path): a fixed ordering makes runs
  // repeatable bit for bit.
  int mumps_pivot_order = 7;
  int print_level = 0;  // [print_level] 0 is silent; the banner is always off
  // Polled at every Ipopt iteration; returning true stops the solve
  // (kCancelled).
  std::function<bool()> cancel;
  // Checked at every Ipopt iteration; once passed the solve stops (kTimeLimit).
  std::optional<std::chrono::steady_clock::time_point> deadline;

  std::string Validate() const;
};

// Mesh refinement: re-solve on finer meshes until every interval's relative
// re-integration error is below `tolerance` (GPOPS-II's "mesh tolerance").
struct MeshRefinementSettings {
  double tolerance = 1e-4;
  int max_passes = 10;
  int max_pieces =
      4;  // an interval is split into at most this many parts per pass
  int max_intervals_per_phase = 4000;
  // Passes after the first start from the previous pass's multipliers too
  // (TransferDuals), an Ipopt warm start at Settings::warm_start_mu_init;
  // false: from the interpolated primal point alone.
  bool warm_start_duals = false;
  std::string Validate() const;
};

}  // namespace vertiplan::nlp
