#include "solver/nlp/status.h"

namespace vertiplan::nlp {

std::string ToString(Status status) {
  switch (status) {
    case Status::kNotRun:
      return "not_run";
    case Status::kSolved:
      return "solved";
    case Status::kSolvedAcceptable:
      return "solved_acceptable";
    case Status::kMaxIterations:
      return "max_iterations";
    case Status::kTimeLimit:
      return "time_limit";
    case Status::kCancelled:
      return "cancelled";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kNumericalFailure:
      return "numerical_failure";
    case Status::kInvalidInput:
      return "invalid_input";
    case Status::kMeshNotConverged:
      return "mesh_not_converged";
  }
  return "unknown";
}

}  // namespace vertiplan::nlp
