#pragma once

#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/request_limits.h"
#include "api/validation_error.h"

namespace vertiplan::api {

// Raw body -> JSON. Appends too_large (body over limits.max_body_bytes, or
// nesting deeper than limits.max_depth) or malformed_json (with the byte offset
// of the parse failure) at pointer "" and returns nullopt on failure. Never
// throws.
std::optional<nlohmann::json> ParseRequestBody(std::string_view body,
                                               const RequestLimits& limits,
                                               ValidationErrors* errors);

}  // namespace vertiplan::api
