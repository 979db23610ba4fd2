#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace vertiplan::service {

enum class JobState {
  kQueued,
  kRunning,
  kSucceeded,
  kFailed,
  kCancelled,
  kExpired
};

std::string_view JobStateName(JobState s);
bool ParseJobState(std::string_view text, JobState* out);
inline bool IsTerminal(JobState s) {
  return s != JobState::kQueued && s != JobState::kRunning;
}

using SteadyTime = std::chrono::steady_clock::time_point;
using WallTime = std::chrono::system_clock::time_point;

// One planning request from admission to its result. Immutable fields are
// set before the job is shared; the rest is guarded by mu or atomic.
struct Job {
  // Set at admission.
  std::string id;  // = request_id
  std::uint64_t body_hash = 0;
  nlohmann::json request;
  std::string transport = "http";
  std::string site;
  std::string vehicle;
  std::string mission;
  int priority = 0;
  std::optional<SteadyTime> deadline;
  std::optional<WallTime> deadline_wall;
  std::uint64_t seq = 0;
  WallTime created_wall;
  SteadyTime created;

  // Written by the worker while it runs; read by pollers.
  std::atomic<bool> cancel_requested{false};
  std::atomic<int> iteration{0};
  std::atomic<double> objective{std::numeric_limits<double>::quiet_NaN()};

  mutable std::mutex mu;
  mutable std::condition_variable cv;  // notified when the job becomes terminal
  JobState state = JobState::kQueued;
  std::optional<SteadyTime> started;
  std::optional<SteadyTime> finished;
  std::optional<WallTime> finished_wall;
  nlohmann::json result = nullptr;  // v1 response when a solve ran
  std::string error;                // why, for failed/cancelled/expired
  nlohmann::json warm_start = nullptr;

  // Blocks until terminal or until `until`; true when terminal.
  bool WaitTerminal(SteadyTime until) const;
  JobState CurrentState() const;
  // GET /v1/plans/{id} body.
  nlohmann::json ToJson(bool with_result = true) const;
};

// RFC 3339 UTC text of a wall time, with milliseconds.
std::string FormatUtc(WallTime t);

}  // namespace vertiplan::service
