#pragma once

#include <nlohmann/json.hpp>

#include "api/mission_handler.h"
#include "solver/missions/vtol_takeoff.h"

namespace vertiplan::api {

// Mission kind "vtol_takeoff": the tilt-wing eVTOL vertical takeoff (seed 001),
// divide and conquer from INDI-flown guesses, NLP.
class VtolTakeoffHandler final : public MissionHandler {
 public:
  std::string_view kind() const override { return "vtol_takeoff"; }
  nlohmann::json Describe() const override;
  void Validate(const nlohmann::json& request_json,
                ValidationErrors* errors) const override;
  PlanResponse Solve(const PlanRequest& request,
                     const SolveControl& control) const override;
};

// The spec, guess kind and options a request's "mission" and "solver"
// objects describe. Errors get absolute pointers; false when there is any.
bool VtolTakeoffFromRequest(const nlohmann::json& mission,
                            const nlohmann::json& solver,
                            missions::VtolTakeoffSpec* spec,
                            missions::VtolGuessKind* guess,
                            missions::VtolSolveOptions* options,
                            ValidationErrors* errors);

}  // namespace vertiplan::api
