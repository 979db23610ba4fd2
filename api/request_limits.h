#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace vertiplan::api {

// Bounds of the v1 envelope. One place so validation, the JSON Schema
// (proto/json/v1/plan_request.schema.json) and docs/api.md agree; a test
// checks the schema against these numbers.
namespace limits {
inline constexpr std::size_t kMaxRequestIdLength = 128;
inline constexpr std::size_t kMaxSiteIdLength = 64;
inline constexpr std::size_t kMaxVehicleLength = 64;
inline constexpr std::size_t kMaxMissionKindLength = 64;
inline constexpr std::size_t kMaxDeadlineLength = 40;
inline constexpr int kMinPriority = 0;
inline constexpr int kMaxPriority = 100;
inline constexpr std::int64_t kMinTimeoutMs = 1;
inline constexpr std::int64_t kMaxTimeoutMs = 86'400'000;  // one day
inline constexpr int kMinMaxIterations = 1;
inline constexpr int kMaxMaxIterations = 100'000;
inline constexpr double kMaxTolerance = 1.0;  // and > 0
}  // namespace limits

// Size limits applied to a raw request body before it is parsed.
struct RequestLimits {
  // Bodies above this are rejected with too_large (HTTP 413).
  std::size_t max_body_bytes = 1 << 20;  // 1 MiB
  // Arrays/objects nested deeper than this are rejected with too_large.
  std::size_t max_depth = 32;
  // "" or a message naming the bad field and the rule.
  std::string Validate() const {
    if (max_body_bytes == 0) return "max_body_bytes: must be > 0";
    if (max_depth == 0) return "max_depth: must be > 0";
    return "";
  }
};

}  // namespace vertiplan::api
