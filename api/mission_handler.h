#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/plan_request.h"
#include "api/plan_response.h"
#include "api/solve_control.h"
#include "api/validation_error.h"

namespace vertiplan::api {

// One mission kind ("cruise_descent", "runway_landing", ...): validates its
// parameters, builds the solver problem, solves, and encodes the result.
// Implementations live in api/missions/<kind>.cc and never throw.
class MissionHandler {
 public:
  virtual ~MissionHandler() = default;
  virtual std::string_view kind() const = 0;
  // Parameters with units, defaults and ranges, for GET /v1/missions.
  virtual nlohmann::json Describe() const = 0;
  // Appends one error per violation of request.mission's parameters
  // (pointers absolute, e.g. "/mission/rta_s").
  virtual void Validate(const nlohmann::json& request_json,
                        ValidationErrors* errors) const = 0;
  // Runs the solve; request is already validated.
  virtual PlanResponse Solve(const PlanRequest& request,
                             const SolveControl& control) const = 0;
};

}  // namespace vertiplan::api
