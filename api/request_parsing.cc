#include "api/request_parsing.h"

#include <string>

#include "api/error_codes.h"

namespace vertiplan::api {

std::optional<nlohmann::json> ParseRequestBody(std::string_view body,
                                               const RequestLimits& limits,
                                               ValidationErrors* errors) {
  if (body.size() > limits.max_body_bytes) {
    errors->push_back({"", std::string(codes::kTooLarge),
                       "body is " + std::to_string(body.size()) +
                           " bytes; the limit is " +
                           std::to_string(limits.max_body_bytes)});
    return std::nullopt;
  }
  struct TooDeep {};
  try {
    return nlohmann::json::parse(
        body, [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
          // Deep nesting is never a plan; refusing it keeps recursive code
          // downstream (handlers, dump()) off the edge of the stack.
          if (static_cast<std::size_t>(depth) > limits.max_depth) {
            throw TooDeep{};
          }
          return true;
        });
  } catch (const TooDeep&) {
    errors->push_back({"", std::string(codes::kTooLarge),
                       "nesting is deeper than the limit of " +
                           std::to_string(limits.max_depth) + " levels"});
  } catch (const nlohmann::json::parse_error& e) {
    // what() starts with "[json.exception.parse_error.N] "; keep the rest.
    std::string what = e.what();
    if (auto pos = what.find("] "); pos != std::string::npos) {
      what = what.substr(pos + 2);
    }
    errors->push_back({"", std::string(codes::kMalformedJson),
                       "not well-formed JSON (byte " + std::to_string(e.byte) +
                           "): " + what});
  } catch (const std::exception& e) {
    errors->push_back({"", std::string(codes::kMalformedJson),
                       std::string("not well-formed JSON: ") + e.what()});
  }
  return std::nullopt;
}

}  // namespace vertiplan::api
