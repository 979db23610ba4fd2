#include "clients/cpp/plan_summary.h"

#include <cstdio>
#include <vector>

#include "clients/cpp/trajectory_channels.h"

namespace vertiplan::client {

using nlohmann::json;

namespace {

// The first numeric member named in keys, searched in the given objects and
// one level below them (e.g. report.solver.iterations).
std::optional<double> FindNumber(const std::vector<const json*>& where,
                                 std::initializer_list<const char*> keys) {
  for (const char* key : keys) {
    for (const json* obj : where) {
      if (!obj->is_object()) continue;
      if (auto it = obj->find(key); it != obj->end() && it->is_number()) {
        return it->get<double>();
      }
    }
  }
  for (const char* key : keys) {
    for (const json* obj : where) {
      if (!obj->is_object()) continue;
      for (const auto& [k, v] : obj->items()) {
        if (!v.is_object()) continue;
        if (auto it = v.find(key); it != v.end() && it->is_number()) {
          return it->get<double>();
        }
      }
    }
  }
  return std::nullopt;
}

std::string Fmt(const std::optional<double>& v, const char* unit) {
  if (!v) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g%s", *v, unit);
  return buf;
}

}  // namespace

PlanSummary Summarise(const Job& job) {
  PlanSummary s;
  s.id = job.id;
  s.state = std::string(ToString(job.state));
  s.objective = job.objective;
  s.iterations = job.iteration;
  if (!job.has_result()) return s;
  const json& r = job.result;
  s.status = r.value("status", "");
  s.message = r.value("message", "");
  static const json kEmpty = json::object();
  const json& report = r.contains("report") ? r["report"] : kEmpty;
  const json& cert = r.contains("certificate") ? r["certificate"] : kEmpty;
  const std::vector<const json*> where = {&report, &cert};
  if (auto v = FindNumber(where, {"objective", "final_objective", "cost"})) {
    s.objective = v;
  }
  if (auto v = FindNumber(where, {"energy_j", "energy"})) {
    s.energy_j = v;
  } else if (auto kwh = FindNumber(where, {"energy_kwh"})) {
    s.energy_j = *kwh * 3.6e6;
  }
  if (auto v = FindNumber(where, {"duration_s", "total_time_s", "time_s"})) {
    s.duration_s = v;
  } else if (r.contains("trajectory")) {
    std::vector<PhaseChannels> phases;
    if (ReadPhases(r["trajectory"], &phases).empty()) {
      const auto& t0 = phases.front().series.at("t");
      const auto& t1 = phases.back().series.at("t");
      s.duration_s = t1.back() - t0.front();
    }
  }
  if (auto it = report.find("iterations"); it != report.end()) {
    if (it->is_number()) s.iterations = it->get<int>();
    if (it->is_array()) s.iterations = static_cast<int>(it->size());
  } else if (auto v = FindNumber(where, {"iterations", "iteration_count"})) {
    s.iterations = static_cast<int>(*v);
  }
  if (auto it = cert.find("passed"); it != cert.end() && it->is_boolean()) {
    s.certified = it->get<bool>();
  }
  if (auto it = r.find("error"); it != r.end() && it->is_object()) {
    s.error_code = it->value("code", "");
  }
  return s;
}

std::string FormatSummary(const PlanSummary& s) {
  std::vector<std::pair<std::string, std::string>> rows = {
      {"id", s.id},
      {"state", s.state},
      {"status", s.status.empty() ? "-" : s.status},
      {"objective", Fmt(s.objective, "")},
      {"energy", s.energy_j ? Fmt(*s.energy_j / 1000.0, " kJ") : "-"},
      {"duration", Fmt(s.duration_s, " s")},
      {"iterations", s.iterations ? std::to_string(*s.iterations) : "-"},
      {"certificate", s.certified ? (*s.certified ? "passed" : "FAILED") : "-"},
  };
  if (!s.error_code.empty()) rows.emplace_back("error", s.error_code);
  if (!s.message.empty()) rows.emplace_back("message", s.message);
  std::string out;
  for (const auto& [k, v] : rows) {
    char buf[16];
    std::snprintf(buf, sizeof(buf), "%-12s", k.c_str());
    out += buf + v + "\n";
  }
  return out;
}

}  // namespace vertiplan::client
