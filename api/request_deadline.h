#pragma once

#include <chrono>
#include <optional>

#include "api/plan_request.h"

namespace vertiplan::api {

// The request's own deadline on the steady clock: "deadline" (RFC 3339 UTC,
// mapped through the wall clock read at now_system) or "timeout_ms" counted
// from now_steady. nullopt when the request has neither. Callers pass the
// admission time for timeout_ms, so queue wait counts against it.
std::optional<std::chrono::steady_clock::time_point> RequestDeadline(
    const PlanRequest& request,
    std::chrono::system_clock::time_point now_system,
    std::chrono::steady_clock::time_point now_steady);

}  // namespace vertiplan::api
