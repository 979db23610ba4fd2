#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace vertiplan::api {

enum class Method { kAuto, kScp, kNlp };

// The "solver" object of a v1 request.
struct SolverOptions {
  Method method = Method::kAuto;
  std::optional<int> max_iterations;  // mission default when absent
  std::optional<double> tolerance;
  nlohmann::json extra = nlohmann::json::object();  // method-specific options
};

// The v1 planning request envelope (proto/json/v1/plan_request.schema.json).
struct PlanRequest {
  std::string request_id;  // client-supplied or generated
  std::string site_id;     // vertiport or runway
  std::string vehicle;     // vehicle model, e.g. "ehang184"
  std::string mission_kind;
  nlohmann::json mission = nlohmann::json::object();  // whole "mission" object
  SolverOptions solver;
  int priority = 0;                     // higher first
  std::optional<std::string> deadline;  // RFC 3339 UTC
  std::optional<std::int64_t> timeout_ms;
};

}  // namespace vertiplan::api
