#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

namespace vertiplan::api {

// Parses an RFC 3339 timestamp in UTC: "YYYY-MM-DDThh:mm:ss[.frac]Z"
// (upper- or lower-case T and Z). Offsets other than Z are rejected on
// purpose: the v1 contract says deadlines are UTC. nullopt when invalid.
std::optional<std::chrono::system_clock::time_point> ParseRfc3339Utc(
    std::string_view text);

// "YYYY-MM-DDThh:mm:ss.mmmZ".
std::string FormatRfc3339Utc(std::chrono::system_clock::time_point t);

}  // namespace vertiplan::api
