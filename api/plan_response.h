#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace vertiplan::api {

// Outcome of a plan. Codes from the shared registry (service-conventions §5.8).
enum class PlanStatus {
  kOk,            // converged and certified
  kNotConverged,  // iteration limit; best iterate returned
  kDeadline,      // deadline hit; best iterate returned
  kCancelled,
  kNoSolution,  // infeasible or diverged
  kInvalidInput,
  kNotImplemented,
  kInternal,
};

// ok: converged and certified.
constexpr bool IsOk(PlanStatus s) { return s == PlanStatus::kOk; }
// The response carries a solver iterate (possibly not converged).
constexpr bool CarriesIterate(PlanStatus s) {
  return s == PlanStatus::kOk || s == PlanStatus::kNotConverged ||
         s == PlanStatus::kDeadline;
}
// The request was refused before any solve because of the request itself.
constexpr bool IsRequestError(PlanStatus s) {
  return s == PlanStatus::kInvalidInput || s == PlanStatus::kNotImplemented;
}

// The v1 response envelope (proto/json/v1/plan_response.schema.json).
struct PlanResponse {
  std::string request_id;
  PlanStatus status = PlanStatus::kInternal;
  std::string message = "no solve ran";
  nlohmann::json trajectory = nlohmann::json::object();
  nlohmann::json report =
      nlohmann::json::object();  // iterations, timings, history
  // {"passed": bool, ...figures}: whether the plan was verified to fly.
  nlohmann::json certificate = {{"passed", false}};
  nlohmann::json warm_start = nullptr;  // which cache entry was used, if any
  // RFC 9457 problem object (api/problem_details.h) when the plan failed
  // before or instead of a solve (invalid input, not implemented, ...).
  nlohmann::json error = nullptr;
};

}  // namespace vertiplan::api
