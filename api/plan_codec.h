#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/plan_request.h"
#include "api/plan_response.h"
#include "api/validation_error.h"

namespace vertiplan::api {

// Wire names: "auto" | "scp" | "nlp".
std::string_view ToString(Method m);
bool FromString(std::string_view text, Method* out);

// Wire names: "ok" | "not_converged" | "deadline" | "cancelled" |
// "no_solution" | "invalid_input" | "not_implemented" | "internal".
std::string_view ToString(PlanStatus s);
bool FromString(std::string_view text, PlanStatus* out);

// json -> PlanRequest. Runs ValidateEnvelope (appending every violation to
// *errors) and returns nullopt if it found any. Mission parameters are not
// checked here (ValidatePlanRequest does, through the mission's handler).
// An absent request_id is replaced by a generated UUIDv4.
std::optional<PlanRequest> DecodePlanRequest(const nlohmann::json& request,
                                             ValidationErrors* errors);

// PlanRequest -> json, the inverse of DecodePlanRequest (absent optionals
// stay absent; solver.extra members are merged back into "solver").
nlohmann::json EncodePlanRequest(const PlanRequest& request);

// PlanResponse -> json (proto/json/v1/plan_response.schema.json). "error"
// appears only when set.
nlohmann::json EncodePlanResponse(const PlanResponse& response);

// json -> PlanResponse, for clients and tests. nullopt with *error set when
// the object does not follow the response schema.
std::optional<PlanResponse> DecodePlanResponse(const nlohmann::json& response,
                                               std::string* error);

}  // namespace vertiplan::api
