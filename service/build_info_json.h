#pragma once

#include <nlohmann/json.hpp>

namespace vertiplan::service {

// Body of GET /v1/version: version, git commit, build type, dependencies.
nlohmann::json BuildInfoJson();

}  // namespace vertiplan::service
