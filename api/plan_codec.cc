#include "api/plan_codec.h"

#include <array>
#include <utility>

#include "api/request_validation.h"
#include "api/uuid.h"

namespace vertiplan::api {
namespace {

using nlohmann::json;

constexpr std::array<std::pair<Method, std::string_view>, 3> kMethods = {{
    {Method::kAuto, "auto"},
    {Method::kScp, "scp"},
    {Method::kNlp, "nlp"},
}};

constexpr std::array<std::pair<PlanStatus, std::string_view>, 8> kStatuses = {{
    {PlanStatus::kOk, "ok"},
    {PlanStatus::kNotConverged, "not_converged"},
    {PlanStatus::kDeadline, "deadline"},
    {PlanStatus::kCancelled, "cancelled"},
    {PlanStatus::kNoSolution, "no_solution"},
    {PlanStatus::kInvalidInput, "invalid_input"},
    {PlanStatus::kNotImplemented, "not_implemented"},
    {PlanStatus::kInternal, "internal"},
}};

template <typename E, std::size_t N>
std::string_view Name(const std::array<std::pair<E, std::string_view>, N>& t,
                      E e) {
  for (const auto& [v, n] : t) {
    if (v == e) return n;
  }
  return "unknown";
}

template <typename E, std::size_t N>
bool Parse(const std::array<std::pair<E, std::string_view>, N>& t,
           std::string_view text, E* out) {
  for (const auto& [v, n] : t) {
    if (n == text) {
      *out = v;
      return true;
    }
  }
  return false;
}

}  // namespace

std::string_view ToString(Method m) { return Name(kMethods, m); }
bool FromString(std::string_view text, Method* out) {
  return Parse(kMethods, text, out);
}
std::string_view ToString(PlanStatus s) { return Name(kStatuses, s); }
bool FromString(std::string_view text, PlanStatus* out) {
  return Parse(kStatuses, text, out);
}

std::optional<PlanRequest> DecodePlanRequest(const json& j,
                                             ValidationErrors* errors) {
  const std::size_t before = errors->size();
  ValidateEnvelope(j, errors);
  if (errors->size() != before) return std::nullopt;
  PlanRequest r;
  r.request_id = j.contains("request_id") ? j["request_id"].get<std::string>()
                                          : GenerateUuidV4();
  r.site_id = j["site_id"].get<std::string>();
  r.vehicle = j["vehicle"].get<std::string>();
  r.mission = j["mission"];
  r.mission_kind = r.mission["kind"].get<std::string>();
  if (auto it = j.find("solver"); it != j.end()) {
    for (const auto& [key, value] : it->items()) {
      if (key == "method") {
        FromString(value.get<std::string>(), &r.solver.method);
      } else if (key == "max_iterations") {
        r.solver.max_iterations = static_cast<int>(value.get<double>());
      } else if (key == "tolerance") {
        r.solver.tolerance = value.get<double>();
      } else {
        r.solver.extra[key] = value;
      }
    }
  }
  if (auto it = j.find("priority"); it != j.end()) {
    r.priority = static_cast<int>(it->get<double>());
  }
  if (auto it = j.find("deadline"); it != j.end()) {
    r.deadline = it->get<std::string>();
  }
  if (auto it = j.find("timeout_ms"); it != j.end()) {
    r.timeout_ms = static_cast<std::int64_t>(it->get<double>());
  }
  return r;
}

json EncodePlanRequest(const PlanRequest& r) {
  json j = json::object();
  j["request_id"] = r.request_id;
  j["site_id"] = r.site_id;
  j["vehicle"] = r.vehicle;
  j["mission"] = r.mission.is_object() ? r.mission : json::object();
  j["mission"]["kind"] = r.mission_kind;
  json solver = r.solver.extra.is_object() ? r.solver.extra : json::object();
  solver["method"] = ToString(r.solver.method);
  if (r.solver.max_iterations)
    solver["max_iterations"] = *r.solver.max_iterations;
  if (r.solver.tolerance) solver["tolerance"] = *r.solver.tolerance;
  j["solver"] = std::move(solver);
  j["priority"] = r.priority;
  if (r.deadline) j["deadline"] = *r.deadline;
  if (r.timeout_ms) j["timeout_ms"] = *r.timeout_ms;
  return j;
}

json EncodePlanResponse(const PlanResponse& r) {
  json j = {
      {"request_id", r.request_id}, {"status", ToString(r.status)},
      {"message", r.message},       {"trajectory", r.trajectory},
      {"report", r.report},         {"certificate", r.certificate},
      {"warm_start", r.warm_start},
  };
  if (!r.error.is_null()) j["error"] = r.error;
  return j;
}

std::optional<PlanResponse> DecodePlanResponse(const json& j,
                                               std::string* error) {
  auto fail = [&](std::string msg) -> std::optional<PlanResponse> {
    *error = std::move(msg);
    return std::nullopt;
  };
  if (!j.is_object()) return fail("response must be an object");
  PlanResponse r;
  const auto id = j.find("request_id");
  if (id == j.end() || !id->is_string())
    return fail("/request_id: required string");
  r.request_id = id->get<std::string>();
  const auto st = j.find("status");
  if (st == j.end() || !st->is_string() ||
      !FromString(st->get_ref<const std::string&>(), &r.status)) {
    return fail("/status: required, one of the PlanStatus names");
  }
  const auto msg = j.find("message");
  if (msg == j.end() || !msg->is_string())
    return fail("/message: required string");
  r.message = msg->get<std::string>();
  for (const char* key : {"trajectory", "report"}) {
    const auto it = j.find(key);
    if (it == j.end() || !it->is_object())
      return fail(std::string("/") + key + ": required object");
  }
  r.trajectory = j["trajectory"];
  r.report = j["report"];
  const auto cert = j.find("certificate");
  if (cert == j.end() || !cert->is_object() || !cert->contains("passed") ||
      !(*cert)["passed"].is_boolean()) {
    return fail("/certificate: required object with boolean \"passed\"");
  }
  r.certificate = *cert;
  r.warm_start = j.value("warm_start", json(nullptr));
  if (auto it = j.find("error"); it != j.end()) {
    if (!it->is_object() && !it->is_null())
      return fail("/error: must be a problem object");
    r.error = *it;
  }
  return r;
}

}  // namespace vertiplan::api
