#pragma once

#include <string>

namespace vertiplan::nlp {

// Outcome of an NLP solve (one mesh) or of a mesh-refinement run.
enum class Status {
  kNotRun,            // sentinel: no solve happened
  kSolved,            // Ipopt converged to the requested tolerance
  kSolvedAcceptable,  // converged to the acceptable tolerance only
  kMaxIterations,
  kTimeLimit,
  kCancelled,         // the cancel callback asked to stop
  kInfeasible,        // locally infeasible (or restoration failed)
  kNumericalFailure,  // step computation failed, invalid numbers, diverging
  kInvalidInput,  // problem, mesh, guess or settings rejected before solving
  kMeshNotConverged,  // every NLP solved but the mesh tolerance was not reached
};

std::string ToString(Status status);
inline bool IsSolved(Status s) {
  return s == Status::kSolved || s == Status::kSolvedAcceptable;
}
inline bool IsFailure(Status s) { return !IsSolved(s) && s != Status::kNotRun; }

}  // namespace vertiplan::nlp
