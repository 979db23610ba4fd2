#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vertiplan::client {

// One input error of a problem+json "errors" member.
struct FieldError {
  std::string pointer;  // JSON pointer into the request, e.g. "/mission/rta_s"
  std::string code;
  std::string detail;
};

// Why a call failed. Either the daemon answered with an RFC 9457 problem
// (http_status > 0, code from the daemon's registry), or the call never got
// a usable answer (http_status == 0 and a client-side code: "transport",
// "bad_response", "client_timeout", "invalid_argument").
struct ClientError {
  int http_status = 0;
  std::string code;
  std::string title;
  std::string detail;
  std::string request_id;
  std::vector<FieldError> errors;
  int retry_after_s = -1;  // Retry-After header of a 503, when given

  bool from_daemon() const { return http_status > 0; }
  // "code (HTTP 422): detail", then one line per field error.
  std::string ToString() const;
};

// A ClientError from an HTTP error answer. body may be problem+json or
// anything else (then code is "http_<status>" and detail the body's start).
ClientError ErrorFromResponse(int http_status, const std::string& body,
                              const std::string& retry_after_header);

ClientError LocalError(std::string code, std::string detail);

}  // namespace vertiplan::client
