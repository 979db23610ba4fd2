#pragma once

#include <string>
#include <vector>

namespace vertiplan::api {

// One violation of the request contract.
struct ValidationError {
  std::string
      pointer;  // RFC 6901 JSON pointer into the request, e.g. "/mission/rta_s"
  std::string code;  // stable code from api/error_codes.h, e.g. "out_of_range"
  std::string message;  // names the rule broken, e.g. "must be > 0 (got -3)"
};

using ValidationErrors = std::vector<ValidationError>;

}  // namespace vertiplan::api
