#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include "solver/conic/status.h"
#include "solver/scp/result.h"

namespace vertiplan::scp {

// True when the loop must stop before `iteration`: the cancel callback says so
// or the deadline has passed. Sets `status` (kCancelled / kDeadline) and a
// message naming the iteration. Both hooks are optional.
bool StopRequested(
    const std::function<bool()>& should_cancel,
    const std::optional<std::chrono::steady_clock::time_point>& deadline,
    int iteration, Status* status, std::string* message);

// What a subproblem that did not solve means for the SCP loop.
Status FromConicStatus(conic::Status status);

}  // namespace vertiplan::scp
