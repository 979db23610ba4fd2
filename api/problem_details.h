#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/validation_error.h"

namespace vertiplan::api {

inline constexpr std::string_view kProblemContentType =
    "application/problem+json";

// An RFC 9457 problem. type, title and status come from the error-code
// registry (api/error_codes.h); code, request_id and errors are extension
// members. Serialised by ToJson().
struct ProblemDetails {
  std::string type;         // "/problems/<code>"
  std::string title;        // registry title of code
  int status = 500;         // registry HTTP status of code
  std::string detail;       // this occurrence, human readable
  std::string instance;     // e.g. "/v1/plans/<id>"; omitted when empty
  std::string code;         // stable registry code
  std::string request_id;   // omitted when empty
  ValidationErrors errors;  // input errors: [{pointer, code, detail}]
  // More extension members (e.g. {"retry_after_s": 2}); merged into the
  // top level, never overriding the members above.
  nlohmann::json extensions = nlohmann::json::object();

  nlohmann::json ToJson() const;
};

// "/problems/<code>": a stable relative URI reference (RFC 9457 §3.1.1).
std::string ProblemTypeUri(std::string_view code);

// A problem for one registry code. An unregistered code is a programming
// error: the problem becomes "internal" and detail says which code it was.
ProblemDetails MakeProblem(std::string_view code, std::string detail,
                           std::string request_id = "",
                           std::string instance = "");

// At most this many entries go into "errors"; the count of the rest is the
// extension member "errors_omitted", so a hostile body cannot make the
// answer arbitrarily large.
inline constexpr std::size_t kMaxProblemErrors = 100;

// A problem for input errors. When every error has the same code, that code
// (and its status: 413 too_large, 422 infeasible_input, 501 not_implemented,
// ...) is the problem's; otherwise "invalid_request" (400). errors must not
// be empty.
ProblemDetails MakeValidationProblem(const ValidationErrors& errors,
                                     std::string request_id = "",
                                     std::string instance = "");

// Parses a problem object (clients and tests). nullopt when a required
// member (type, title, status, code) is missing or mistyped.
std::optional<ProblemDetails> ProblemFromJson(const nlohmann::json& j);

}  // namespace vertiplan::api
