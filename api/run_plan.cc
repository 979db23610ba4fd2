#include "api/run_plan.h"

#include <chrono>
#include <exception>
#include <string>

#include "api/error_codes.h"
#include "api/plan_codec.h"
#include "api/problem_details.h"
#include "api/request_deadline.h"
#include "api/request_parsing.h"
#include "api/request_validation.h"
#include "api/uuid.h"

namespace vertiplan::api {
namespace {

using nlohmann::json;

// The client's request_id when it is usable, else a fresh UUID, so even a
// rejected request gets an id to log and echo.
std::string RequestIdOf(const json& request) {
  if (request.is_object()) {
    if (auto it = request.find("request_id");
        it != request.end() && it->is_string() &&
        IsValidRequestId(it->get_ref<const std::string&>())) {
      return it->get<std::string>();
    }
  }
  return GenerateUuidV4();
}

json InvalidResponse(const ValidationErrors& errors,
                     const std::string& request_id) {
  const ProblemDetails p = MakeValidationProblem(errors, request_id);
  PlanStatus status = PlanStatus::kInvalidInput;
  if (p.code == codes::kNotImplemented) status = PlanStatus::kNotImplemented;
  if (p.code == codes::kInternal) status = PlanStatus::kInternal;
  return EncodePlanResponse(FailureResponse(request_id, status, p.ToJson()));
}

json Internal(const std::string& request_id, const std::string& detail) {
  const ProblemDetails p = MakeProblem(codes::kInternal, detail, request_id);
  return EncodePlanResponse(
      FailureResponse(request_id, PlanStatus::kInternal, p.ToJson()));
}

json RunValidated(const json& request, const SolveControl& control,
                  const MissionCatalog& missions, std::string* request_id) {
  *request_id = RequestIdOf(request);
  ValidationErrors errors;
  ValidatePlanRequest(request, &errors, missions);
  if (!errors.empty()) return InvalidResponse(errors, *request_id);
  std::optional<PlanRequest> decoded = DecodePlanRequest(request, &errors);
  if (!decoded) return InvalidResponse(errors, *request_id);
  PlanRequest& req = *decoded;
  req.request_id = *request_id;

  const MissionHandler* handler = missions.Find(req.mission_kind);
  if (handler == nullptr) {
    // ValidatePlanRequest rejects unknown kinds, so this is a registry bug.
    return Internal(req.request_id, "no handler for validated mission kind \"" +
                                        req.mission_kind + "\"");
  }

  SolveControl effective = control;
  const auto own = RequestDeadline(req, std::chrono::system_clock::now(),
                                   std::chrono::steady_clock::now());
  if (own && (!effective.deadline || *own < *effective.deadline)) {
    effective.deadline = own;
  }
  if (effective.deadline &&
      *effective.deadline <= std::chrono::steady_clock::now()) {
    const ProblemDetails p = MakeProblem(
        codes::kDeadlinePassed, "the deadline passed before the solve started",
        req.request_id);
    return EncodePlanResponse(
        FailureResponse(req.request_id, PlanStatus::kDeadline, p.ToJson()));
  }
  if (effective.should_cancel && effective.should_cancel()) {
    PlanResponse r;
    r.request_id = req.request_id;
    r.status = PlanStatus::kCancelled;
    r.message = "cancelled before the solve started";
    return EncodePlanResponse(r);
  }

  PlanResponse response = handler->Solve(req, effective);
  if (response.request_id.empty()) response.request_id = req.request_id;
  if (response.request_id != req.request_id) {
    return Internal(req.request_id, "mission handler \"" + req.mission_kind +
                                        "\" answered for request_id \"" +
                                        response.request_id + "\"");
  }
  if (!response.certificate.is_object() ||
      !response.certificate.contains("passed") ||
      !response.certificate["passed"].is_boolean()) {
    return Internal(req.request_id, "mission handler \"" + req.mission_kind +
                                        "\" returned a certificate without "
                                        "a boolean \"passed\"");
  }
  if (!response.trajectory.is_object() || !response.report.is_object()) {
    return Internal(req.request_id,
                    "mission handler \"" + req.mission_kind +
                        "\" returned a non-object trajectory or report");
  }
  return EncodePlanResponse(response);
}

}  // namespace

PlanResponse FailureResponse(std::string request_id, PlanStatus status,
                             const json& problem) {
  PlanResponse r;
  r.request_id = std::move(request_id);
  r.status = status;
  r.message = problem.value("detail", problem.value("title", "failed"));
  r.error = problem;
  return r;
}

json RunPlan(const json& request, const SolveControl& control,
             const MissionCatalog& missions) {
  std::string request_id;
  try {
    return RunValidated(request, control, missions, &request_id);
  } catch (const std::exception& e) {
    if (request_id.empty()) request_id = GenerateUuidV4();
    return Internal(request_id,
                    std::string("unexpected exception: ") + e.what());
  } catch (...) {
    if (request_id.empty()) request_id = GenerateUuidV4();
    return Internal(request_id, "unexpected non-standard exception");
  }
}

json RunPlanBody(std::string_view body, const SolveControl& control,
                 const RequestLimits& limits, const MissionCatalog& missions) {
  ValidationErrors errors;
  std::optional<json> parsed = ParseRequestBody(body, limits, &errors);
  if (!parsed) {
    try {
      return InvalidResponse(errors, GenerateUuidV4());
    } catch (...) {
      return json{{"status", "internal"}, {"message", "encoding failed"}};
    }
  }
  return RunPlan(*parsed, control, missions);
}

}  // namespace vertiplan::api
