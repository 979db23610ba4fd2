#pragma once

#include <nlohmann/json.hpp>

#include "api/solve_control.h"

namespace vertiplan::service {

// What the daemon needs from the planning pipeline. The product binds it to
// the api layer (api_pipeline.h); scheduler unit tests use test doubles.
// Implementations are thread-safe and never throw.
class Pipeline {
 public:
  virtual ~Pipeline() = default;

  struct Verdict {
    int http_status = 0;  // 0: admissible; else 400 or 422
    // problem+json for a rejected request (code, errors with pointers).
    nlohmann::json problem = nullptr;
  };
  // Validates one decoded request body (request_id already filled in).
  virtual Verdict Validate(const nlohmann::json& request) const = 0;
  // Runs a validated request to a v1 response JSON on the calling thread.
  virtual nlohmann::json Run(const nlohmann::json& request,
                             const api::SolveControl& control) const = 0;
  // Body of GET /v1/missions.
  virtual nlohmann::json Missions() const = 0;
};

}  // namespace vertiplan::service
