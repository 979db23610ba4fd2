#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace vertiplan::service {

// problem+json (RFC 9457) for errors the service itself raises (transport,
// admission, lookup), built by the api layer's builder from the shared code
// registry (api/error_codes.h), so status and title follow the code. With a
// pointer, "errors" holds that one input error.
nlohmann::json ServiceProblem(
    std::string_view code, const std::string& detail,
    const std::string& request_id, const std::string& instance,
    std::optional<std::string> pointer = std::nullopt);

inline constexpr const char* kProblemContentType = "application/problem+json";

}  // namespace vertiplan::service
