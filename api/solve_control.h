#pragma once

#include <chrono>
#include <functional>
#include <optional>

#include <nlohmann/json.hpp>

namespace vertiplan::api {

// Progress of a running solve, reported once per outer iteration.
struct Progress {
  int iteration = 0;
  double objective = 0.0;
};

// What the caller (CLI or service worker) hands a mission solve.
struct SolveControl {
  // Polled every iteration; true stops the solve (status "cancelled").
  std::function<bool()> should_cancel;
  // Absolute deadline; past it the best iterate is returned with status
  // "deadline".
  std::optional<std::chrono::steady_clock::time_point> deadline;
  std::function<void(const Progress&)> on_progress;
  // A cached converged result (the response "trajectory" JSON) to warm-start
  // from.
  const nlohmann::json* warm_start = nullptr;
};

}  // namespace vertiplan::api
