#pragma once

#include <string_view>

#include <nlohmann/json.hpp>

#include "api/mission_catalog.h"
#include "api/validation_error.h"

namespace vertiplan::api {

// Checks the v1 envelope (everything but the mission's own parameters) and
// appends one error per violation, each with an RFC 6901 pointer, a code
// from api/error_codes.h and a message naming the rule. Never stops at the
// first violation.
void ValidateEnvelope(const nlohmann::json& request, ValidationErrors* errors);

// The request_id rule alone (1-128 characters of A-Z a-z 0-9 . _ : -), for
// transports that take an id from a header such as X-Request-ID.
bool IsValidRequestId(std::string_view id);

// The whole contract: the envelope, then mission.kind against the registry
// (unknown_mission_kind listing the known kinds, or not_implemented for a
// documented kind this build lacks), then the mission's parameters through
// its MissionHandler::Validate. Mission parameters are checked even when the
// envelope has errors, so a client sees every violation at once; a handler
// is called only when mission is an object with a well-formed kind. A
// handler that throws yields an "internal" error at /mission. Never throws.
void ValidatePlanRequest(const nlohmann::json& request,
                         ValidationErrors* errors,
                         const MissionCatalog& missions = BuiltinMissions());

}  // namespace vertiplan::api
