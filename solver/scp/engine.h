#pragma once

#include <chrono>
#include <functional>
#include <optional>

#include "solver/scp/options.h"
#include "solver/scp/result.h"
#include "solver/transcription/transcription.h"

namespace vertiplan::scp {

// Hooks the caller hands the loop; all optional.
struct Control {
  std::function<bool()> should_cancel;  // polled every iteration
  std::optional<std::chrono::steady_clock::time_point> deadline;
  std::function<void(const IterationRecord&)> on_iteration;
  // Mission diagnostic recorded per iteration (e.g. relaxation gap).
  std::function<double(const Eigen::VectorXd& z)> diagnostic;
};

// Sequential convex programming on a trapezoidal transcription, from the
// physical decision vector z0. Never throws.
Result Solve(transcription::Transcription& transcription,
             const Eigen::VectorXd& z0, const Options& options,
             const Control& control = {});

}  // namespace vertiplan::scp
