#pragma once

#include <vector>

#include <Eigen/Dense>

#include "solver/nlp/result.h"
#include "solver/nlp/settings.h"
#include "solver/transcription/collocation.h"
#include "solver/transcription/collocation_problem.h"

namespace vertiplan::nlp {

// Where a solve starts. The first one given wins: `x` (a primal point of the
// very same NLP, with multipliers if `lambda`, `z_lower`, `z_upper` are set:
// Ipopt is then warm-started), else `solution` (any mesh, interpolated),
// else `function` with `durations`.
struct InitialGuess {
  Eigen::VectorXd x, lambda, z_lower, z_upper;
  // Multipliers of the interpolant rows (Settings::bound_control_interpolant);
  // zeros when the size differs.
  Eigen::VectorXd lambda_interpolant;
  const transcription::CollocationSolution* solution = nullptr;
  std::vector<double> durations;
  transcription::Collocation::GuessFunction function;
  // The primal point is close to a solution (a refined mesh, a cached plan):
  // Ipopt then starts with Settings::warm_mu_init and a small bound push.
  bool near_solution = false;
};

// Transcribes `problem` on `meshes` with settings.scheme and solves it with
// Ipopt. Never throws; failures are in the status and message.
Result Solve(const transcription::CollocationProblem& problem,
             const std::vector<transcription::PhaseMesh>& meshes,
             const Settings& settings, const InitialGuess& guess);

}  // namespace vertiplan::nlp
