#include "clients/cpp/job.h"

#include <array>
#include <utility>

namespace vertiplan::client {

namespace {

constexpr std::array<std::pair<JobState, std::string_view>, 6> kStates = {{
    {JobState::kQueued, "queued"},
    {JobState::kRunning, "running"},
    {JobState::kSucceeded, "succeeded"},
    {JobState::kFailed, "failed"},
    {JobState::kCancelled, "cancelled"},
    {JobState::kExpired, "expired"},
}};

}  // namespace

std::string_view ToString(JobState s) {
  for (const auto& [v, n] : kStates) {
    if (v == s) return n;
  }
  return "unknown";
}

JobState JobStateFromString(std::string_view s) {
  for (const auto& [v, n] : kStates) {
    if (n == s) return v;
  }
  return JobState::kUnknown;
}

std::optional<Job> ParseJob(const nlohmann::json& j, std::string* error) {
  if (!j.is_object()) {
    *error = "job must be a JSON object";
    return std::nullopt;
  }
  Job job;
  const auto id = j.find("id");
  if (id == j.end() || !id->is_string()) {
    *error = "job has no string \"id\"";
    return std::nullopt;
  }
  job.id = id->get<std::string>();
  auto st = j.find("state");
  if (st == j.end()) st = j.find("status");
  if (st == j.end() || !st->is_string() ||
      JobStateFromString(st->get<std::string>()) == JobState::kUnknown) {
    *error = "job \"" + job.id + "\" has no known \"state\"";
    return std::nullopt;
  }
  job.state = JobStateFromString(st->get<std::string>());
  if (auto p = j.find("progress"); p != j.end() && p->is_object()) {
    if (auto it = p->find("iteration"); it != p->end() && it->is_number()) {
      job.iteration = it->get<int>();
    }
    if (auto it = p->find("objective"); it != p->end() && it->is_number()) {
      job.objective = it->get<double>();
    }
  }
  if (auto r = j.find("result"); r != j.end() && r->is_object()) {
    job.result = *r;
  }
  if (auto t = j.find("timings"); t != j.end()) job.timings = *t;
  job.raw = j;
  return job;
}

}  // namespace vertiplan::client
