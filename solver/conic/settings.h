#pragma once

#include <string>

namespace vertiplan::conic {

// Interior-point settings. Every field has a documented default.
struct Settings {
  int max_iterations = 100;
  double time_limit_s = 0.0;  // 0: no limit
  double tol_feas = 1e-8;     // relative primal/dual residual
  double tol_gap_abs = 1e-8;
  double tol_gap_rel = 1e-8;
  double tol_infeas = 1e-8;  // certificate tolerance
  double reduced_tol_factor =
      1e4;                  // "almost solved" when tolerances * factor met
  bool equilibrate = true;  // Ruiz equilibration
  int equilibrate_iterations = 10;
  double static_regularization = 1e-8;
  double dynamic_regularization_eps = 1e-13;
  double dynamic_regularization_delta = 2e-7;
  int refinement_steps = 10;
  std::string kkt_backend = "auto";  // name of the LDL' backend
  int verbosity = 0;  // 0 silent, 1 summary, 2 per iteration (stderr)
  // Fraction of the step to the cone boundary that is taken.
  double step_fraction = 0.99;
  // A step shorter than this stops the iteration (insufficient progress).
  double min_step = 1e-7;
  // Second-order cones of at least this dimension enter the KKT matrix as a
  // diagonal plus two extra rows instead of a dense block. Default 3 (every
  // SOC): the LDL' of a dense block -(H + eps I) loses its last pivot to
  // roundoff once H is ill-conditioned near the optimum (cond ~ w0^4), which
  // the dynamic regularisation then replaces; the expansion has no such
  // cancellation (OCP benchmark: 483 regularised pivots and 16 iterations
  // with dense 4-blocks, none and 12 expanded).
  int soc_expansion_min_dim = 3;
  // Orthant rows of G with a single nonzero (variable bounds) are eliminated
  // from the factored KKT matrix: each adds g^2 / (W_i^2 + eps) to a diagonal
  // entry, and its z is recovered from x after the solve; the refinement
  // still drives the residual of the full unregularised system. Same
  // ordering and, in exact arithmetic, the same factor and iterates; a
  // smaller matrix (OCP 100/4/3: KKT dimension 2087 -> 1691).
  bool eliminate_bounds = true;
  // Second-order cones whose t-row is constant (no variable: ||G_u x - h_u||
  // <= h_t, e.g. a bound on a control's magnitude) and whose other rows have
  // at most one nonzero each, in distinct columns, leave the factored matrix:
  // G' H^-1 G, with H^-1 = eta^-2 (2 Jw (Jw)' - J) in closed form, is added
  // to the columns' block (on the u rows a sum of positive terms, no
  // cancellation), z is recovered after the solve, and the refinement drives
  // the residual of the full system as with eliminate_bounds. OCP 100/4/3:
  // KKT dimension 1691 -> 1097 with the bounds eliminated, 12 % faster than
  // the full KKT, same iterations on every benchmark case (docs/conic.md).
  bool condense_socs = true;
  // Refinement stops when the residual is below abs + rel * ||rhs||_inf.
  double refinement_abs_tol = 1e-12;
  double refinement_rel_tol = 1e-13;
  // Inexact Newton: inside the iteration, refinement also stops once the
  // residual is below this fraction of min(max(||r_x||, ||r_z||), mu) (scaled
  // problem, inf-norms), since a direction error far below what the step
  // removes does not change the iterates. 0 disables it. Early iterations
  // then skip the refinement (OCP benchmark: 11 -> 6 refinement steps on
  // 100/4/3, iteration counts unchanged); near the optimum the bound falls
  // below the first solve's error and refinement runs as before. 3e-4 and
  // above lost accuracy on an ill-conditioned RCAM subproblem.
  double refinement_inexact_fraction = 1e-4;

  // Empty when valid; otherwise "Settings.<field> = <value>: <rule>".
  std::string Validate() const;
};

// True for the names Settings::kkt_backend accepts: "auto" (= "ldl"), "ldl"
// (our sparse LDL' with sign-aware dynamic regularisation, AMD ordering) and
// "eigen" (Eigen's SimplicialLDLT with AMD ordering; allocates per
// factorisation).
bool IsKnownKktBackend(const std::string& name);

}  // namespace vertiplan::conic
