#pragma once

#include <vector>

#include "solver/nlp/result.h"
#include "solver/nlp/settings.h"
#include "solver/nlp/solver.h"
#include "solver/transcription/collocation_mesh.h"
#include "solver/transcription/collocation_problem.h"

namespace vertiplan::nlp {

struct MeshPass {
  int pass = 0;
  std::vector<int> intervals;  // per phase
  int nlp_iterations = 0;
  double objective = 0.0;
  double max_error = 0.0;  // relative re-integration error after this pass
  double solve_seconds = 0.0;
  Status status = Status::kNotRun;
};

struct RefinementResult {
  Status status = Status::kNotRun;
  std::string message;
  Result final;  // the last NLP solve
  std::vector<MeshPass> passes;
  std::vector<std::vector<double>>
      errors;  // per phase, per interval, of the final mesh
  double max_error = std::numeric_limits<double>::quiet_NaN();
  int total_iterations = 0;
  double total_seconds = 0.0;
  bool is_solved() const { return IsSolved(status); }
};

// Solve, measure every interval's error by re-integration, split the intervals
// above the tolerance (into ceil((e/tol)^(1/(order+1))) parts, 2..max_pieces),
// re-solve warm-started from the interpolated solution; until every interval
// meets mesh.tolerance (kSolved) or the passes run out (kMeshNotConverged).
RefinementResult SolveWithMeshRefinement(
    const transcription::CollocationProblem& problem,
    std::vector<transcription::PhaseMesh> meshes, const Settings& settings,
    const MeshRefinementSettings& mesh, const InitialGuess& guess);

}  // namespace vertiplan::nlp
