#pragma once

#include <string_view>

namespace vertiplan::service {

// proto/openapi/vertiplan.v1.json, embedded at build time; served at
// GET /v1/openapi.json.
std::string_view OpenApiDocument();

}  // namespace vertiplan::service
