#pragma once

#include <span>
#include <string_view>

namespace vertiplan::api {

// One entry of the error-code registry. Codes are stable: clients switch on
// them, so a code is never renamed or reused for another meaning.
struct ErrorCodeInfo {
  std::string_view code;         // snake_case, e.g. "out_of_range"
  std::string_view title;        // short human summary (problem+json "title")
  int http_status;               // status a transport answers with
  std::string_view description;  // when the code is used
};

// Code names as constants, so a typo is a compile error.
namespace codes {
inline constexpr std::string_view kInvalidRequest = "invalid_request";
inline constexpr std::string_view kMalformedJson = "malformed_json";
inline constexpr std::string_view kWrongType = "wrong_type";
inline constexpr std::string_view kRequired = "required";
inline constexpr std::string_view kOutOfRange = "out_of_range";
inline constexpr std::string_view kUnknownField = "unknown_field";
inline constexpr std::string_view kUnknownMissionKind = "unknown_mission_kind";
inline constexpr std::string_view kInvalidFormat = "invalid_format";
inline constexpr std::string_view kInvalidValue = "invalid_value";
inline constexpr std::string_view kMutuallyExclusive = "mutually_exclusive";
inline constexpr std::string_view kTooLarge = "too_large";
inline constexpr std::string_view kUnsupportedMediaType =
    "unsupported_media_type";
inline constexpr std::string_view kMethodNotAllowed = "method_not_allowed";
inline constexpr std::string_view kConflict = "conflict";
inline constexpr std::string_view kNotFound = "not_found";
inline constexpr std::string_view kInfeasibleInput = "infeasible_input";
inline constexpr std::string_view kDeadlinePassed = "deadline_passed";
inline constexpr std::string_view kQueueFull = "queue_full";
inline constexpr std::string_view kDraining = "draining";
inline constexpr std::string_view kNotImplemented = "not_implemented";
inline constexpr std::string_view kIoError = "io_error";
inline constexpr std::string_view kInternal = "internal";
}  // namespace codes

// The whole registry, in documentation order.
std::span<const ErrorCodeInfo> AllErrorCodes();

// nullptr when the code is not registered.
const ErrorCodeInfo* FindErrorCode(std::string_view code);

// Like FindErrorCode, but an unregistered code maps to "internal" so a
// transport always has a status to answer with.
const ErrorCodeInfo& ErrorCodeOrInternal(std::string_view code);

}  // namespace vertiplan::api
