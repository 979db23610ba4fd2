#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "api/plan_request.h"
#include "api/plan_response.h"
#include "api/solve_control.h"
#include "api/validation_error.h"
#include "solver/missions/vtol_procedure.h"
#include "solver/missions/vtol_solve.h"
#include "solver/missions/vtol_takeoff.h"

namespace vertiplan::api {

// Shared by vtol_takeoff and vtol_landing: the procedure volume object
// ("volume"), the guess kind ("guess") and the solver options ("solver"),
// with errors at absolute pointers.
void VtolVolumeFromJson(const nlohmann::json& mission,
                        missions::VtolProcedureVolume* volume,
                        ValidationErrors* errors);
void VtolGuessFromJson(const nlohmann::json& mission,
                       missions::VtolGuessKind* kind, ValidationErrors* errors);
void VtolSolverFromJson(const nlohmann::json& solver, int num_phases,
                        missions::VtolSolveOptions* options,
                        ValidationErrors* errors);
// obj[key] in [lo, hi] (scaled by unit) into *out; absent: unchanged.
void VtolNumber(const nlohmann::json& obj, const std::string& key,
                const std::string& ptr, double lo, double hi, double unit,
                double* out, ValidationErrors* errors);
void VtolVec3(const nlohmann::json& obj, const std::string& key,
              const std::string& ptr, Eigen::Vector3d* out,
              ValidationErrors* errors);

// The response for a VTOL result: status, trajectory (per phase: t_s,
// states, controls by name), report (stages, phases, timings, history),
// certificate.
PlanResponse VtolResponse(const PlanRequest& request,
                          const missions::VtolResult& result);

nlohmann::json VtolSolverDescription();

}  // namespace vertiplan::api
