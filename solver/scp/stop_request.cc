#include "solver/scp/stop_request.h"

namespace vertiplan::scp {

bool StopRequested(
    const std::function<bool()>& should_cancel,
    const std::optional<std::chrono::steady_clock::time_point>& deadline,
    int iteration, Status* status, std::string* message) {
  if (should_cancel && should_cancel()) {
    *status = Status::kCancelled;
    *message = "cancelled before iteration " + std::to_string(iteration);
    return true;
  }
  if (deadline && std::chrono::steady_clock::now() >= *deadline) {
    *status = Status::kDeadline;
    *message = "deadline reached before iteration " + std::to_string(iteration);
    return true;
  }
  return false;
}

Status FromConicStatus(conic::Status status) {
  if (status == conic::Status::kCancelled) return Status::kCancelled;
  if (conic::IsInfeasible(status)) return Status::kSubproblemInfeasible;
  return Status::kSubproblemFailed;
}

}  // namespace vertiplan::scp
