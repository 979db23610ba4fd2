#pragma once

#include <string_view>

namespace vertiplan::conic {

// Outcome of a conic solve. kUnsolved until Solve() has run.
enum class Status {
  kUnsolved,
  kSolved,
  kAlmostSolved,      // reduced tolerances met; the solution is usable
  kPrimalInfeasible,  // Solution carries a Farkas certificate (y, z)
  kDualInfeasible,    // Solution carries an unbounded ray x
  kMaxIterations,
  kTimeLimit,
  kNumericalError,
  kCancelled,     // the callback asked to stop
  kInvalidInput,  // problem data or settings failed validation
};

std::string_view ToString(Status status);

inline bool IsSolved(Status s) {
  return s == Status::kSolved || s == Status::kAlmostSolved;
}
inline bool IsInfeasible(Status s) {
  return s == Status::kPrimalInfeasible || s == Status::kDualInfeasible;
}

}  // namespace vertiplan::conic
