#pragma once

#include <vector>

#include "solver/conic/info.h"
#include "solver/scp/options.h"

namespace vertiplan::scp {

// How accurately the robust loop asks for a subproblem, and when it stops an
// interior-point solve early. The conic solver's tolerances are fixed at its
// Setup() (about 2.3 ms for the cruise/descent subproblem, as much as 8 of its
// interior-point iterations), so the loop applies these tests per
// interior-point iteration, on the records the solver keeps in
// Info::history, through its per-iteration callback.

// Loose tolerance for a subproblem about a reference whose max scaled defect
// is reference_defect: min(inexact_max_tolerance, inexact_defect_fraction *
// reference_defect) when that is above the conic settings' own tolerances
// (tol_feas and the gap tolerances), else 0: solve to the conic settings.
double InexactTolerance(const Options& options, double reference_defect);

// An interior-point iterate that meets a loose tolerance: relative primal and
// dual residuals at most tol, and the gap at most tol relative to the
// objective (at least 1).
bool MeetsTolerance(const conic::IterationRecord& record, double tol);

// The interior-point history of a subproblem without slacks shows it to be
// nearly infeasible (the slack form is the cure, so the solve is given up):
// after min_iterations iterations, the primal residual is above tol_feas and
// above the duality measure mu (complementarity converging while feasibility
// is not), and either it did not halve over the last three iterations while mu
// fell by 100x, or it grew to 10x its best value. On the cruise/descent
// missions such solves otherwise ran to the 40-iteration limit and ended
// infeasible or solved to reduced accuracy only.
bool NearlyInfeasible(const std::vector<conic::IterationRecord>& history,
                      double tol_feas, int min_iterations);

}  // namespace vertiplan::scp
