#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "solver/conic/settings.h"

namespace vertiplan::scp {

// kPaper: the cruise/descent paper's method as published: hard linearised
// dynamics, fixed box trust region (47), stop when (65) holds.
// kRobust: SCvx-style: l1-penalised virtual control on the defects, the same
// box scaled by an adaptive radius, acceptance on the true nonlinear cost
// plus the defect penalty; converged on step (65) and defect.
enum class Mode { kPaper, kRobust };

std::string_view ToString(Mode mode);

struct Options {
  Mode mode = Mode::kRobust;
  int max_iterations = 50;  // subproblems solved, rejected ones included

  // Trust region (47), physical units: per phase, per state; and per phase on
  // the duration. Infinite entries leave that component free. Required.
  std::vector<Eigen::VectorXd> trust_region_state;
  std::vector<double> trust_region_duration;
  double radius_factor = 1.0;  // multiplies the box (Table 4 sweep)

  // Stopping test (65): sup |x^k - x^(k-1)| <= tolerance, per phase per state,
  // and on the durations. Required.
  std::vector<Eigen::VectorXd> tolerance_state;
  std::vector<double> tolerance_duration;

  // Robust mode.
  double virtual_control_weight = 1e3;  // on the scaled l1 defect
  double defect_tolerance = 1e-8;       // max scaled |defect| to converge
  // Converged also when the model predicts less merit decrease than this
  // (relative to the merit) and the defects are within tolerance; at a
  // reference already within defect_tolerance, less decrease of its cost
  // part (the penalty on residual defects below the tolerance is noise).
  double merit_tolerance = 1e-7;
  double rho0 = 0.0;    // below: reject the step and shrink
  double rho1 = 0.25;   // below: accept and shrink
  double rho2 = 0.9;    // above: accept and grow
  double shrink = 0.5;  // radius multipliers
  double grow = 2.0;
  // A rejected step (rho < rho0) shrinks the radius by the model
  // 1 - rho ~ c r^rejection_exponent of its mismatch (second-order error
  // over a first-order decrease): the factor that brings 1 - rho down to
  // 1 - rejection_target_rho, never more than `shrink`, at least 1e-3.
  // One rejection then lands where a run of halvings did.
  // rejection_exponent = 0 keeps the plain `shrink`.
  double rejection_exponent = 1.5;
  double rejection_target_rho = 0.5;
  // Below: give up (trust region collapsed). Small enough that the endgame
  // radius (floored at twice this) can land a 1e-7 defect within tolerance.
  double min_radius_factor = 1e-5;
  double max_radius_factor = 1.0;  // never larger than the baseline box
  // Endgame: after an accepted step whose candidate has a max scaled defect
  // in (defect_tolerance, endgame_defect], the radius is capped so that the
  // step's second-order defect, modelled as c r^2 from this step, is
  // endgame_safety * defect_tolerance. endgame_defect = 0 disables it.
  // 2e-5 rather than 1e-5: scenario 1's sixth step leaves 1.7e-5, and at
  // 1e-5 the loop went on at a larger radius into a rejected step and three
  // polishing iterations (11 instead of 7). Safety 0.15 rather than 0.25:
  // the defect left is not purely c r^2 (at 0.25 the capped step left
  // 1.1e-8, one more iteration). Neutral on the Monte Carlo samples
  // (docs/scp.md, "Iteration policy").
  double endgame_defect = 2e-5;
  double endgame_safety = 0.15;
  // Proximal term w * sum (xhat - xhat_bar)^2 over the scaled states of all
  // nodes (robust mode): damps drift along nearly flat cost directions,
  // which otherwise leaves wiggles that bulge through state bounds between
  // nodes. Not part of the acceptance test's model decrease.
  double proximal_weight = 1e-3;
  // Infeasibility (robust mode): the run ends kInfeasible, the virtual
  // control not driven to zero, when the reference's max scaled defect stays
  // above infeasible_defect and either it stalls (the reference merit falls
  // by less than stall_tolerance, relative, over stall_iterations
  // iterations) or it runs out of iterations or radius after at least
  // stall_iterations iterations with the last accepted subproblem still
  // using more than infeasible_defect of virtual control (l1, scaled).
  // stall_iterations = 0 disables both.
  double infeasible_defect = 1e-4;
  int stall_iterations = 10;
  double stall_tolerance = 1e-3;

  // Robust mode, virtual control on demand: the subproblems start with the
  // linearised defects as equalities (and, with path_slack_on_demand, the
  // transcription's path rows as hard rows); the first subproblem the conic
  // solver does not solve (e.g. infeasible: the linearisation cannot meet
  // the boundary conditions inside the trust region) switches the run to
  // the penalised slacks for good, at the same radius. On feasible missions
  // the virtual control of the accepted steps was ~1e-12 anyway, and the
  // slack columns (two per defect) cost interior-point iterations. The
  // merit and the acceptance test are the same in both forms. false: slacks
  // from the first subproblem on.
  bool virtual_control_on_demand = true;
  bool path_slack_on_demand = true;

  // Inexact subproblems (robust mode): while the reference is far from
  // feasible its step is judged on a nonlinear defect (the step's own
  // second-order error) far above what the last interior-point iterations
  // refine, so such a subproblem is solved only to
  //   tol = min(inexact_max_tolerance, inexact_defect_fraction * d),
  // d the reference's max scaled defect, on the relative primal and dual
  // residuals and the gap (relative to the objective), when tol is looser
  // than `conic`'s tolerances (subproblem_accuracy.h), and only in a form
  // without slacks (with them, the loop is past a failed hard subproblem
  // and the penalty merit decides the infeasibility verdict: at 3 % of the
  // trust region, inexact soft subproblems kept a false infeasible verdict
  // from the stall test and ran to the iteration limit). Convergence is only
  // ever declared on a subproblem solved to `conic`'s tolerances: an
  // inexact step that would converge is taken and the next subproblem,
  // about a reference within defect_tolerance, is solved in full.
  // inexact_defect_fraction = 0 disables it. The defaults keep the four
  // cruise/descent regression objectives within 1e-7 (relative) of the
  // exact loop's and every seeded Monte Carlo run's verdict; looser ones
  // saved more interior-point iterations but moved the end point in the
  // flat valley along the transition time by up to 2e-5, and at 1e-5 an
  // edge-of-envelope run no longer converged (docs/scp.md, "Inexact
  // subproblems").
  double inexact_defect_fraction = 1e-3;
  double inexact_max_tolerance = 1e-6;
  // Robust mode: each subproblem after the first of a form starts from this
  // weight times the previous one's solution (solved to the conic
  // tolerances or to an inexact one) plus the rest of the cold start
  // (conic::Solver::SetWarmStart; after Skajaa, Andersen and Ye). 0 starts
  // every subproblem cold. Measured (scp_trace, SCP_TRACE_SET=
  // warm_start_weight=0 vs the default): interior-point iterations 87 -> 67,
  // 103 -> 78, 174 -> 150, 180 -> 151 on scenario 1 P5 / P4 and scenario 2
  // P5 / P4, same SCP iterations, certified, objectives within 3e-8; the
  // Monte Carlo (300 runs at 5 % / 10 %) 168 / 134 converged against 167 /
  // 134 cold. The optimal faces are degenerate, so a warm start returns
  // another optimal point and moves the path slightly (docs/scp.md).
  double warm_start_weight = 0.9;
  // Slacks on demand: a subproblem of a form without slacks whose
  // interior-point iterates show it nearly infeasible (primal residual
  // stalled or growing above tol_feas while complementarity converges; see
  // NearlyInfeasible()) is given up after at least this many iterations and
  // the next form takes over at once, as it would after the 40-iteration
  // limit. 0 disables it.
  int nearly_infeasible_min_iterations = 8;

  // Cost scale of the subproblem objective; 0: |cost of the first reference|.
  double cost_scale = 0.0;

  conic::Settings conic;

  // Empty when valid; otherwise "Options.<field> = <value>: <rule>".
  std::string Validate(int num_phases) const;
};

}  // namespace vertiplan::scp
