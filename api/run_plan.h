#pragma once

#include <string_view>

#include <nlohmann/json.hpp>

#include "api/mission_catalog.h"
#include "api/plan_response.h"
#include "api/request_limits.h"
#include "api/solve_control.h"

namespace vertiplan::api {

// The in-process pipeline for one request: decode -> validate (envelope and
// mission parameters) -> find the mission handler -> Solve -> encode.
// Returns the v1 response JSON (plan_response.schema.json). Never throws:
// invalid input gives status "invalid_input" (or "not_implemented") with a
// problem object in "error"; an exception or a malformed handler result
// gives status "internal". The request's deadline/timeout_ms tightens
// control.deadline (the earlier wins, timeout_ms counted from this call);
// a deadline already past gives status "deadline" with code
// deadline_passed, unsolved.
nlohmann::json RunPlan(const nlohmann::json& request,
                       const SolveControl& control,
                       const MissionCatalog& missions = BuiltinMissions());

// Same on a raw body: too_large / malformed_json become an "invalid_input"
// response whose error is the problem.
nlohmann::json RunPlanBody(std::string_view body, const SolveControl& control,
                           const RequestLimits& limits = {},
                           const MissionCatalog& missions = BuiltinMissions());

// The PlanResponse form of a pipeline failure before any solve.
PlanResponse FailureResponse(std::string request_id, PlanStatus status,
                             const nlohmann::json& problem);

}  // namespace vertiplan::api
