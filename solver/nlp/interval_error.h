#pragma once

#include <vector>

#include "solver/transcription/collocation_problem.h"
#include "solver/transcription/collocation_solution.h"

namespace vertiplan::nlp {

// Relative error of the collocation states on each mesh interval, found by
// re-integration (the measure behind GPOPS-II's mesh tolerance): from the
// collocated state at the interval start, integrate x' = f(x, u(t)) with the
// scheme's control interpolant by adaptive Dormand-Prince, and compare with
// the state interpolant at 4 points of the interval:
//   e_k = max_{i, r} |x_int,i(r) - x_sim,i(r)| / (1 + max_j |x_i(t_j)|)
// (denominator over the phase). errors[p][k] for phase p, interval k.
std::vector<std::vector<double>> IntervalErrors(
    const transcription::CollocationProblem& problem,
    const transcription::CollocationSolution& s);

double MaxError(const std::vector<std::vector<double>>& errors);

}  // namespace vertiplan::nlp
