#pragma once

#include <exception>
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
// A spec's Validate() message v ("field: rule") as an error at the
// request's pointer: the vector field spec_vector (e.g. "waypoint_n") is
// request_vector ("waypoint_m") there, and "volume.x" is "volume/x".
// Nothing when v is empty.
void VtolSpecError(const std::string& v, const std::string& spec_vector,
                   const std::string& request_vector, ValidationErrors* errors);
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

// The Validate of both VTOL handlers: `from_request` on the request's
// "mission" and "solver" objects (empty when absent).
template <class Spec, class FromRequest>
void ValidateVtolRequest(const nlohmann::json& request_json,
                         FromRequest from_request, ValidationErrors* errors) {
  Spec spec;
  missions::VtolGuessKind guess;
  missions::VtolSolveOptions options;
  const auto member = [&](const char* key) {
    return request_json.contains(key) ? request_json[key]
                                      : nlohmann::json::object();
  };
  from_request(member("mission"), member("solver"), &spec, &guess, &options,
               errors);
}

// The Solve of both VTOL handlers: refuses method "scp", carries the
// envelope's solver fields into the mission's solver options, parses the
// spec with `from_request` and answers with `solve`'s result. Never throws.
template <class Spec, class FromRequest, class SolveFn>
PlanResponse SolveVtolRequest(const std::string& kind,
                              const PlanRequest& request,
                              const SolveControl& control,
                              FromRequest from_request, SolveFn solve) {
  PlanResponse resp;
  resp.request_id = request.request_id;
  try {
    if (request.solver.method == Method::kScp) {
      resp.status = PlanStatus::kNotImplemented;
      resp.message = kind +
                     ": method \"scp\" is not implemented; use \"nlp\" or "
                     "\"auto\"";
      return resp;
    }
    nlohmann::json solver = request.solver.extra.is_object()
                                ? request.solver.extra
                                : nlohmann::json::object();
    if (request.solver.max_iterations)
      solver["max_iterations"] = *request.solver.max_iterations;
    if (request.solver.tolerance)
      solver["tolerance"] = *request.solver.tolerance;
    Spec spec;
    missions::VtolGuessKind guess;
    missions::VtolSolveOptions options;
    ValidationErrors errors;
    if (!from_request(request.mission, solver, &spec, &guess, &options,
                      &errors)) {
      resp.status = PlanStatus::kInvalidInput;
      resp.message = errors.front().pointer + ": " + errors.front().message;
      return resp;
    }
    options.cancel = control.should_cancel;
    options.deadline = control.deadline;
    resp = VtolResponse(request, solve(spec, options, guess));
  } catch (const std::exception& ex) {
    resp = {};
    resp.request_id = request.request_id;
    resp.status = PlanStatus::kInternal;
    resp.message = kind + ": internal error: " + ex.what();
  }
  return resp;
}

}  // namespace vertiplan::api
