#pragma once

#include <nlohmann/json.hpp>

#include "api/mission_handler.h"
#include "solver/missions/runway_landing.h"

namespace vertiplan::api {

// Mission kind "runway_landing": the RCAM 6-DoF approach and landing with
// runway alignment (seed 002), solved by xPTR.
class RunwayLandingHandler final : public MissionHandler {
 public:
  std::string_view kind() const override { return "runway_landing"; }
  nlohmann::json Describe() const override;
  void Validate(const nlohmann::json& request_json,
                ValidationErrors* errors) const override;
  PlanResponse Solve(const PlanRequest& request,
                     const SolveControl& control) const override;
};

// The spec a request's "mission" and "solver" objects describe. Errors get
// absolute pointers; returns false when there is any.
bool RunwayLandingFromRequest(const nlohmann::json& mission,
                              const nlohmann::json& solver,
                              missions::RunwayLandingSpec* spec,
                              ValidationErrors* errors);

}  // namespace vertiplan::api
