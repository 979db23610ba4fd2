#include "solver/conic/status.h"

namespace vertiplan::conic {

std::string_view ToString(Status status) {
  switch (status) {
    case Status::kUnsolved:
      return "unsolved";
    case Status::kSolved:
      return "solved";
    case Status::kAlmostSolved:
      return "almost_solved";
    case Status::kPrimalInfeasible:
      return "primal_infeasible";
    case Status::kDualInfeasible:
      return "dual_infeasible";
    case Status::kMaxIterations:
      return "max_iterations";
    case Status::kTimeLimit:
      return "time_limit";
    case Status::kNumericalError:
      return "numerical_error";
    case Status::kCancelled:
      return "cancelled";
    case Status::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

}  // namespace vertiplan::conic
