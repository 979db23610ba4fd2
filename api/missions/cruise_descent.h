#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "api/mission_handler.h"
#include "solver/missions/cruise_descent.h"
#include "solver/missions/cruise_descent_solve.h"

namespace vertiplan::api {

// Mission kind "cruise_descent": the two-phase EHang 184 cruise and
// descent/landing with a fixed arrival time (seed 000), solved by SCP.
class CruiseDescentHandler final : public MissionHandler {
 public:
  std::string_view kind() const override { return "cruise_descent"; }
  nlohmann::json Describe() const override;
  void Validate(const nlohmann::json& request_json,
                ValidationErrors* errors) const override;
  PlanResponse Solve(const PlanRequest& request,
                     const SolveControl& control) const override;
};

// The mission spec and solve options a (validated) request describes;
// exposed for the study command and tests. Errors go to `errors` with
// absolute pointers.
bool CruiseDescentFromRequest(const nlohmann::json& mission,
                              const nlohmann::json& solver,
                              missions::CruiseDescentSpec* spec,
                              missions::CruiseDescentSolveOptions* options,
                              ValidationErrors* errors);

// The response parts of a solve outcome.
nlohmann::json CruiseDescentTrajectoryJson(
    const missions::CruiseDescentOutcome& out);
nlohmann::json CruiseDescentReportJson(
    const missions::CruiseDescentSpec& spec,
    const missions::CruiseDescentSolveOptions& options,
    const missions::CruiseDescentOutcome& out);
nlohmann::json CruiseDescentCertificateJson(
    const missions::CruiseDescentOutcome& out);

}  // namespace vertiplan::api
