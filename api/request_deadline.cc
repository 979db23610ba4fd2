#include "api/request_deadline.h"

#include "api/rfc3339.h"

namespace vertiplan::api {

std::optional<std::chrono::steady_clock::time_point> RequestDeadline(
    const PlanRequest& request,
    std::chrono::system_clock::time_point now_system,
    std::chrono::steady_clock::time_point now_steady) {
  if (request.timeout_ms) {
    return now_steady + std::chrono::milliseconds(*request.timeout_ms);
  }
  if (request.deadline) {
    const auto wall = ParseRfc3339Utc(*request.deadline);
    if (!wall) return std::nullopt;  // validation rejects this earlier
    return now_steady +
           std::chrono::duration_cast<std::chrono::steady_clock::duration>(
               *wall - now_system);
  }
  return std::nullopt;
}

}  // namespace vertiplan::api
