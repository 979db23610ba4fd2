#include "service/admission.h"

#include "api/error_codes.h"
#include "api/problem_details.h"
#include "api/request_parsing.h"
#include "api/rfc3339.h"
#include "api/uuid.h"
#include "service/logging.h"
#include "service/problem.h"
#include "service/request_id.h"

namespace vertiplan::service {
namespace {

// reason is the vertiplan_rejected_total label.
Admission Refuse(ServiceContext& ctx, const std::string& transport,
                 std::string_view code, const std::string& detail,
                 const std::string& request_id, const std::string& reason,
                 std::optional<std::string> pointer = std::nullopt) {
  Admission a;
  a.request_id = request_id;
  a.problem = ServiceProblem(code, detail, request_id, "/v1/plans", pointer);
  a.http_status = a.problem.value("status", 500);
  int status = a.http_status;
  a.retry_after = status == 503;
  ctx.metrics.CountRejected(reason);
  ctx.metrics.CountRequest(transport, status == 503   ? "rejected"
                                      : status == 409 ? "conflict"
                                                      : "invalid");
  logging::Info("request refused", {{"request_id", request_id},
                                    {"transport", transport},
                                    {"status", status},
                                    {"code", code},
                                    {"outcome", reason}});
  return a;
}

// A known job under this id: the same body is the same job.
Admission Known(ServiceContext& ctx, const std::shared_ptr<Job>& job,
                std::uint64_t hash, const std::string& transport) {
  if (job->body_hash != hash) {
    return Refuse(
        ctx, transport, api::codes::kConflict,
        "request_id \"" + job->id + "\" was already used with a different body",
        job->id, "conflict", "/request_id");
  }
  Admission a;
  a.job = job;
  a.duplicate = true;
  a.request_id = job->id;
  a.http_status = IsTerminal(job->CurrentState()) ? 200 : 202;
  ctx.metrics.CountRequest(transport, "duplicate");
  return a;
}

std::string StringField(const nlohmann::json& j, const char* key) {
  if (j.contains(key) && j[key].is_string()) return j[key].get<std::string>();
  return "";
}

}  // namespace

Admission Admit(ServiceContext& ctx, const std::string& body,
                const std::string& header_request_id,
                const std::string& transport) {
  // Every answer carries an id, even a refusal before the body is read.
  std::string fallback_id = IsValidRequestId(header_request_id)
                                ? header_request_id
                                : api::GenerateUuidV4();
  if (ctx.draining.load()) {
    return Refuse(ctx, transport, api::codes::kDraining,
                  "the daemon is shutting down and accepts no new requests",
                  fallback_id, "draining");
  }
  api::ValidationErrors parse_errors;
  api::RequestLimits limits;
  limits.max_body_bytes = static_cast<std::size_t>(ctx.config.max_body_bytes);
  std::optional<nlohmann::json> parsed =
      api::ParseRequestBody(body, limits, &parse_errors);
  if (!parsed) {
    Admission a = Refuse(ctx, transport, parse_errors.front().code,
                         parse_errors.front().message, fallback_id,
                         parse_errors.front().code == api::codes::kTooLarge
                             ? "too_large"
                             : "malformed");
    a.problem =
        api::MakeValidationProblem(parse_errors, fallback_id, "/v1/plans")
            .ToJson();
    return a;
  }
  nlohmann::json j = std::move(*parsed);
  if (!j.is_object()) {
    return Refuse(ctx, transport, api::codes::kWrongType,
                  "the request body must be a JSON object", fallback_id,
                  "invalid", "");
  }
  // The job id is the client's request_id; a malformed one is reported by
  // validation below, under an id that is safe to echo.
  std::string id;
  if (j.contains("request_id") && j["request_id"].is_string() &&
      IsValidRequestId(j["request_id"].get<std::string>())) {
    id = j["request_id"].get<std::string>();
  } else if (!j.contains("request_id")) {
    id = fallback_id;
    j["request_id"] = id;
  } else {
    id = fallback_id;
  }
  // nlohmann objects are key-sorted, so dump() is a canonical form.
  std::uint64_t hash = Fingerprint(j.dump());
  if (auto known = ctx.store.Find(id))
    return Known(ctx, known, hash, transport);

  Pipeline::Verdict verdict = ctx.pipeline->Validate(j);
  if (verdict.http_status != 0) {
    Admission a =
        Refuse(ctx, transport, verdict.problem.value("code", "invalid_request"),
               verdict.problem.value("detail", ""), id,
               verdict.http_status == 422 ? "infeasible" : "invalid");
    // The pipeline's own problem (with every error and pointer) wins.
    if (verdict.problem.is_object()) {
      for (const auto& [k, v] : verdict.problem.items()) a.problem[k] = v;
    }
    a.problem["status"] = verdict.http_status;
    a.http_status = verdict.http_status;
    a.problem["request_id"] = id;
    a.problem["instance"] = "/v1/plans";
    return a;
  }

  auto job = std::make_shared<Job>();
  job->id = id;
  job->body_hash = hash;
  job->transport = transport;
  job->site = StringField(j, "site_id");
  job->vehicle = StringField(j, "vehicle");
  if (j.contains("mission") && j["mission"].is_object()) {
    job->mission = StringField(j["mission"], "kind");
  }
  // Validation accepts any integral number (3 and 3.0 alike), so read it the
  // same way: is_number_integer() alone dropped 3.0 to the default 0.
  if (j.contains("priority") && j["priority"].is_number()) {
    job->priority = static_cast<int>(j["priority"].get<double>());
  }
  job->created = std::chrono::steady_clock::now();
  job->created_wall = std::chrono::system_clock::now();
  // The earlier of an absolute deadline and a relative timeout.
  if (j.contains("deadline") && j["deadline"].is_string()) {
    auto wall = api::ParseRfc3339Utc(j["deadline"].get<std::string>());
    if (!wall) {
      return Refuse(ctx, transport, api::codes::kInvalidFormat,
                    "deadline must be an RFC 3339 UTC timestamp", id, "invalid",
                    "/deadline");
    }
    job->deadline_wall = *wall;
  }
  if (j.contains("timeout_ms") && j["timeout_ms"].is_number()) {
    auto wall = job->created_wall +
                std::chrono::duration_cast<std::chrono::system_clock::duration>(
                    std::chrono::duration<double, std::milli>(
                        j["timeout_ms"].get<double>()));
    if (!job->deadline_wall || wall < *job->deadline_wall) {
      job->deadline_wall = wall;
    }
  }
  if (job->deadline_wall) {
    if (*job->deadline_wall <= job->created_wall) {
      return Refuse(
          ctx, transport, api::codes::kDeadlinePassed,
          "the request's deadline is not in the future", id, "deadline",
          std::string(j.contains("deadline") ? "/deadline" : "/timeout_ms"));
    }
    job->deadline = job->created + (*job->deadline_wall - job->created_wall);
  }
  job->request = std::move(j);

  std::lock_guard<std::mutex> lock(ctx.admission_mu);
  // A concurrent request with the same id may have won the race.
  if (auto known = ctx.store.Find(id))
    return Known(ctx, known, hash, transport);
  job->seq = ctx.next_seq.fetch_add(1);
  if (!ctx.queue.TryPush(job)) {
    if (ctx.draining.load()) {
      return Refuse(ctx, transport, api::codes::kDraining,
                    "the daemon is shutting down and accepts no new requests",
                    id, "draining");
    }
    return Refuse(ctx, transport, api::codes::kQueueFull,
                  "all " + std::to_string(ctx.config.queue_capacity) +
                      " queue slots are taken; retry later",
                  id, "queue_full");
  }
  ctx.store.Insert(job);
  ctx.metrics.queue_depth().Set(static_cast<double>(ctx.queue.size()));
  ctx.metrics.CountRequest(transport, "accepted");
  logging::Info("request accepted", {{"request_id", id},
                                     {"transport", transport},
                                     {"site", job->site},
                                     {"mission", job->mission},
                                     {"priority", job->priority}});
  Admission a;
  a.http_status = 202;
  a.job = job;
  a.request_id = id;
  return a;
}

}  // namespace vertiplan::service
