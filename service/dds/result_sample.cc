#include "service/dds/result_sample.h"

#include "proto/dds/wire.h"

#include <algorithm>
#include <cstring>

namespace vertiplan::service::dds {
using ::vertiplan::proto::dds::CopyBounded;

namespace {

double NumberOr(const nlohmann::json& j, const char* key, double fallback) {
  auto it = j.find(key);
  if (it != j.end() && it->is_number()) return it->get<double>();
  return fallback;
}

// First key of `keys` that holds a numeric array in `phase`.
const nlohmann::json* ArrayOf(const nlohmann::json& phase,
                              std::initializer_list<const char*> keys) {
  for (const char* k : keys) {
    auto it = phase.find(k);
    if (it != phase.end() && it->is_array()) return &*it;
  }
  return nullptr;
}

std::string StringOr(const nlohmann::json& j, const char* key,
                     const std::string& fallback) {
  if (!j.is_object()) return fallback;
  auto it = j.find(key);
  if (it != j.end() && it->is_string()) return it->get<std::string>();
  return fallback;
}

const nlohmann::json& MemberOrNull(const nlohmann::json& j, const char* key) {
  static const nlohmann::json kNull;
  if (!j.is_object()) return kNull;
  auto it = j.find(key);
  return it == j.end() ? kNull : *it;
}

double At(const nlohmann::json* arr, size_t i) {
  if (arr == nullptr || i >= arr->size() || !(*arr)[i].is_number()) return 0.0;
  return (*arr)[i].get<double>();
}

}  // namespace

WireStatus WireStatusOf(const std::string& s) {
  if (s == "ok" || s == "succeeded") return WireStatus::kOk;
  if (s == "invalid_input" || s == "malformed_json" || s == "wrong_type" ||
      s == "required" || s == "out_of_range" || s == "unknown_field" ||
      s == "unknown_mission_kind" || s == "invalid_format" ||
      s == "too_large" || s == "conflict" || s == "infeasible_input" ||
      s == "deadline_passed" || s == "not_implemented") {
    return WireStatus::kInvalidInput;
  }
  if (s == "no_solution" || s == "not_converged" || s == "failed") {
    return WireStatus::kNoSolution;
  }
  if (s == "deadline" || s == "expired" || s == "timeout") {
    return WireStatus::kTimeout;
  }
  if (s == "cancelled") return WireStatus::kCancelled;
  if (s == "queue_full" || s == "draining" || s == "busy") {
    return WireStatus::kRejectedBusy;
  }
  return WireStatus::kInternal;
}

const char* WireStatusName(WireStatus s) {
  switch (s) {
    case WireStatus::kOk:
      return "ok";
    case WireStatus::kInvalidInput:
      return "invalid_input";
    case WireStatus::kNoSolution:
      return "no_solution";
    case WireStatus::kTimeout:
      return "timeout";
    case WireStatus::kCancelled:
      return "cancelled";
    case WireStatus::kRejectedBusy:
      return "rejected_busy";
    case WireStatus::kInternal:
      return "internal";
  }
  return "internal";
}

ResultSample::ResultSample(const std::string& request_id,
                           const std::string& site_id,
                           const nlohmann::json& response) {
  CopyBounded(sample_.request_id, request_id);
  CopyBounded(sample_.site_id, site_id);
  // A problem+json body carries its code in "code" (its "status" is HTTP's).
  std::string status =
      StringOr(response, "code", StringOr(response, "status", "internal"));
  WireStatus ws = WireStatusOf(status);
  sample_.status_code = static_cast<int32_t>(ws);
  CopyBounded(sample_.status, status);
  std::string message =
      StringOr(response, "message", StringOr(response, "detail", ""));
  CopyBounded(sample_.message, message);

  const nlohmann::json& report = MemberOrNull(response, "report");
  sample_.objective =
      report.is_object() ? NumberOr(report, "objective", 0.0) : 0.0;
  sample_.energy_j =
      report.is_object() ? NumberOr(report, "energy_j", 0.0) : 0.0;
  sample_.iterations =
      report.is_object()
          ? static_cast<int32_t>(NumberOr(report, "iterations", 0.0))
          : 0;
  sample_.solve_time_s =
      report.is_object() ? NumberOr(report, "solve_time_s", 0.0) : 0.0;
  const nlohmann::json& cert = MemberOrNull(response, "certificate");
  if (cert.is_object()) {
    const nlohmann::json& passed = MemberOrNull(cert, "passed");
    sample_.certificate.passed = passed.is_boolean() && passed.get<bool>();
    sample_.certificate.terminal_position_error_m =
        NumberOr(cert, "terminal_position_error_m", 0.0);
    sample_.certificate.terminal_velocity_error_mps =
        NumberOr(cert, "terminal_velocity_error_mps", 0.0);
    sample_.certificate.max_bound_violation_rel =
        NumberOr(cert, "max_bound_violation_rel", 0.0);
  }

  const nlohmann::json& traj = MemberOrNull(response, "trajectory");
  if (traj.is_object() && traj.contains("phases") &&
      traj["phases"].is_array()) {
    const size_t max_phases = 16;
    for (const auto& ph : traj["phases"]) {
      if (phases_.size() == max_phases || !ph.is_object()) break;
      Phase out;
      out.name = StringOr(ph, "name", "");
      const auto* t = ArrayOf(ph, {"t", "time_s"});
      const size_t n = std::min<size_t>(t ? t->size() : 0, 8192);
      const auto* px = ArrayOf(ph, {"x", "north", "px"});
      const auto* py = ArrayOf(ph, {"y", "east", "py"});
      const auto* pz = ArrayOf(ph, {"z", "h", "altitude", "pz"});
      const auto* vx = ArrayOf(ph, {"Vx", "vx", "u"});
      const auto* vy = ArrayOf(ph, {"Vy", "vy", "v"});
      const auto* vz = ArrayOf(ph, {"Vz", "vz", "w"});
      const auto* roll = ArrayOf(ph, {"phi", "roll"});
      const auto* pitch = ArrayOf(ph, {"theta_body", "pitch"});
      const auto* yaw = ArrayOf(ph, {"psi", "yaw"});
      const auto* controls = ArrayOf(ph, {"controls", "u_controls"});
      out.samples.resize(n);
      out.controls.resize(n);
      for (size_t i = 0; i < n; ++i) {
        auto& s = out.samples[i];
        s.t = At(t, i);
        s.position[0] = At(px, i);
        s.position[1] = At(py, i);
        s.position[2] = At(pz, i);
        s.velocity[0] = At(vx, i);
        s.velocity[1] = At(vy, i);
        s.velocity[2] = At(vz, i);
        s.attitude[0] = At(roll, i);
        s.attitude[1] = At(pitch, i);
        s.attitude[2] = At(yaw, i);
        if (controls != nullptr && i < controls->size() &&
            (*controls)[i].is_array()) {
          for (const auto& c : (*controls)[i]) {
            if (out.controls[i].size() == 16) break;
            out.controls[i].push_back(c.is_number() ? c.get<double>() : 0.0);
          }
        }
      }
      phases_.push_back(std::move(out));
    }
  }
  wire_phases_.resize(phases_.size());
  for (size_t p = 0; p < phases_.size(); ++p) {
    Phase& ph = phases_[p];
    for (size_t i = 0; i < ph.samples.size(); ++i) {
      auto& c = ph.controls[i];
      ph.samples[i].controls._maximum = static_cast<uint32_t>(c.size());
      ph.samples[i].controls._length = static_cast<uint32_t>(c.size());
      ph.samples[i].controls._buffer = c.empty() ? nullptr : c.data();
      ph.samples[i].controls._release = false;
    }
    auto& w = wire_phases_[p];
    CopyBounded(w.name, ph.name);
    w.samples._maximum = static_cast<uint32_t>(ph.samples.size());
    w.samples._length = static_cast<uint32_t>(ph.samples.size());
    w.samples._buffer = ph.samples.empty() ? nullptr : ph.samples.data();
    w.samples._release = false;
  }
  sample_.phases._maximum = static_cast<uint32_t>(wire_phases_.size());
  sample_.phases._length = static_cast<uint32_t>(wire_phases_.size());
  sample_.phases._buffer = wire_phases_.empty() ? nullptr : wire_phases_.data();
  sample_.phases._release = false;
  response_json_ = response.dump();
  sample_.response_json = response_json_.data();
}

}  // namespace vertiplan::service::dds
