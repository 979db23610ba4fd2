#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace vertiplan::client {

// Job states of GET /v1/plans/{id}.
enum class JobState {
  kQueued,
  kRunning,
  kSucceeded,
  kFailed,
  kCancelled,
  kExpired,
  kUnknown
};

std::string_view ToString(JobState s);
JobState JobStateFromString(std::string_view s);  // kUnknown if unrecognised
// succeeded | failed | cancelled | expired: the job will not change again.
inline bool IsTerminal(JobState s) {
  return s == JobState::kSucceeded || s == JobState::kFailed ||
         s == JobState::kCancelled || s == JobState::kExpired;
}

// A planning job as the daemon reports it. `raw` is the whole answer so a
// caller can print or inspect members this struct does not model.
struct Job {
  std::string id;
  JobState state = JobState::kUnknown;
  std::optional<int> iteration;     // progress, when the daemon reports it
  std::optional<double> objective;  // progress, when the daemon reports it
  nlohmann::json result = nullptr;  // the v1 plan response, when finished
  nlohmann::json timings = nullptr;
  nlohmann::json raw = nullptr;

  bool done() const { return IsTerminal(state); }
  bool has_result() const { return result.is_object(); }
};

// Parses a job object; nullopt with *error set when it has no string "id" or
// no known "state" (the v1 field is "state"; "status" is accepted too).
std::optional<Job> ParseJob(const nlohmann::json& j, std::string* error);

}  // namespace vertiplan::client
