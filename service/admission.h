#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "service/job.h"
#include "service/service_context.h"

namespace vertiplan::service {

// The outcome of offering one request body to the daemon.
struct Admission {
  int http_status = 0;       // 202 new job; 200/202 known job; 4xx/503 refused
  std::shared_ptr<Job> job;  // set for new and known jobs
  bool duplicate = false;    // same request_id and body as a known job
  nlohmann::json problem = nullptr;  // problem+json when refused
  std::string request_id;            // for X-Request-ID and logs
  bool retry_after = false;          // 503: send Retry-After
};

// Decodes, validates and queues a request body, transport-neutral: size,
// JSON, request id (body, then header_request_id, else a new UUID),
// idempotency (same id + body -> same job; other body -> 409), pipeline
// validation (400/422), deadline already past (422), draining or full queue
// (503). Never blocks on a solve.
Admission Admit(ServiceContext& ctx, const std::string& body,
                const std::string& header_request_id,
                const std::string& transport);

}  // namespace vertiplan::service
