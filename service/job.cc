#include "service/job.h"

#include <cmath>
#include <ctime>

namespace vertiplan::service {
namespace {

constexpr JobState kAllStates[] = {JobState::kQueued,    JobState::kRunning,
                                   JobState::kSucceeded, JobState::kFailed,
                                   JobState::kCancelled, JobState::kExpired};

double Seconds(SteadyTime a, SteadyTime b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

std::string_view JobStateName(JobState s) {
  switch (s) {
    case JobState::kQueued:
      return "queued";
    case JobState::kRunning:
      return "running";
    case JobState::kSucceeded:
      return "succeeded";
    case JobState::kFailed:
      return "failed";
    case JobState::kCancelled:
      return "cancelled";
    case JobState::kExpired:
      return "expired";
  }
  return "failed";
}

bool ParseJobState(std::string_view text, JobState* out) {
  for (JobState s : kAllStates) {
    if (text == JobStateName(s)) {
      *out = s;
      return true;
    }
  }
  return false;
}

std::string FormatUtc(WallTime t) {
  std::time_t secs = std::chrono::system_clock::to_time_t(t);
  auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                t.time_since_epoch())
                .count() %
            1000;
  if (ms < 0) ms += 1000;
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms));
  return out;
}

bool Job::WaitTerminal(SteadyTime until) const {
  std::unique_lock<std::mutex> lock(mu);
  return cv.wait_until(lock, until, [&] { return IsTerminal(state); });
}

JobState Job::CurrentState() const {
  std::lock_guard<std::mutex> lock(mu);
  return state;
}

nlohmann::json Job::ToJson(bool with_result) const {
  std::lock_guard<std::mutex> lock(mu);
  nlohmann::json j = {
      {"id", id},
      {"request_id", id},
      {"state", JobStateName(state)},
      {"site", site},
      {"vehicle", vehicle},
      {"mission", mission},
      {"priority", priority},
      {"created", FormatUtc(created_wall)},
  };
  if (deadline_wall) j["deadline"] = FormatUtc(*deadline_wall);
  double obj = objective.load();
  j["progress"] = {{"iteration", iteration.load()},
                   {"objective", std::isfinite(obj) ? nlohmann::json(obj)
                                                    : nlohmann::json(nullptr)}};
  nlohmann::json timings = nlohmann::json::object();
  auto now = std::chrono::steady_clock::now();
  timings["queue_wait_s"] =
      Seconds(created, started.value_or(finished.value_or(now)));
  if (started) timings["solve_s"] = Seconds(*started, finished.value_or(now));
  if (finished) {
    timings["total_s"] = Seconds(created, *finished);
    j["finished"] = FormatUtc(*finished_wall);
  }
  // Stage timings measured by the pipeline (build, solve, verify, ...).
  if (result.is_object() && result.contains("report") &&
      result["report"].is_object() && result["report"].contains("timings")) {
    timings["stages"] = result["report"]["timings"];
    const auto& st = result["report"]["timings"];
    for (const char* k : {"verify_s", "verify"}) {
      if (st.is_object() && st.contains(k) && st[k].is_number()) {
        timings["verify_s"] = st[k];
      }
    }
  }
  j["timings"] = timings;
  if (!error.empty()) j["error"] = error;
  if (!warm_start.is_null()) j["warm_start"] = warm_start;
  if (with_result && !result.is_null()) j["result"] = result;
  return j;
}

}  // namespace vertiplan::service
