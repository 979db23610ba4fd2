#pragma once

#include <nlohmann/json.hpp>

#include "api/mission_handler.h"
#include "solver/missions/vtol_landing.h"

namespace vertiplan::api {

// Mission kind "vtol_landing": the tilt-wing eVTOL vertical landing (seed 001),
// divide and conquer from INDI-flown guesses, NLP.
class VtolLandingHandler final : public MissionHandler {
 public:
  std::string_view kind() const override { return "vtol_landing"; }
  nlohmann::json Describe() const override;
  void Validate(const nlohmann::json& request_json,
                ValidationErrors* errors) const override;
  PlanResponse Solve(const PlanRequest& request,
                     const SolveControl& control) const override;
};

// The spec, guess kind and options a request's "mission" and "solver"
// objects describe. Errors get absolute pointers; false when there is any.
bool VtolLandingFromRequest(const nlohmann::json& mission,
                            const nlohmann::json& solver,
                            missions::VtolLandingSpec* spec,
                            missions::VtolGuessKind* guess,
                            missions::VtolSolveOptions* options,
                            ValidationErrors* errors);

}  // namespace vertiplan::api
