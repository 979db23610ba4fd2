#include "api/error_codes.h"

#include <array>

namespace vertiplan::api {
namespace {

constexpr std::array kRegistry = {
    ErrorCodeInfo{codes::kInvalidRequest, "Invalid request", 400,
                  "The request violates the contract in several ways; the "
                  "\"errors\" member lists each violation."},
    ErrorCodeInfo{codes::kMalformedJson, "Malformed JSON", 400,
                  "The body is not well-formed JSON (RFC 8259)."},
    ErrorCodeInfo{codes::kWrongType, "Wrong type", 400,
                  "A member has another JSON type than the schema requires."},
    ErrorCodeInfo{codes::kRequired, "Required member missing", 400,
                  "A required member is absent."},
    ErrorCodeInfo{codes::kOutOfRange, "Value out of range", 400,
                  "A number or a length lies outside its allowed range."},
    ErrorCodeInfo{codes::kUnknownField, "Unknown member", 400,
                  "A member the schema does not define (often a typo)."},
    ErrorCodeInfo{codes::kUnknownMissionKind, "Unknown mission kind", 400,
                  "mission.kind names no mission this build knows."},
    ErrorCodeInfo{codes::kInvalidFormat, "Invalid format", 400,
                  "A string does not match its format (charset, pattern, "
                  "RFC 3339 timestamp, UUID)."},
    ErrorCodeInfo{codes::kInvalidValue, "Invalid value", 400,
                  "A value is not one of the allowed values of an "
                  "enumeration."},
    ErrorCodeInfo{codes::kMutuallyExclusive, "Mutually exclusive members", 400,
                  "Two members that exclude each other are both present."},
    ErrorCodeInfo{codes::kTooLarge, "Request too large", 413,
                  "The body, or an array in it, exceeds its size limit."},
    ErrorCodeInfo{codes::kUnsupportedMediaType, "Unsupported media type", 415,
                  "The body is not application/json."},
    ErrorCodeInfo{codes::kMethodNotAllowed, "Method not allowed", 405,
                  "The resource does not support this HTTP method."},
    ErrorCodeInfo{codes::kConflict, "Conflict", 409,
                  "The request_id was already used with another body."},
    ErrorCodeInfo{codes::kNotFound, "Not found", 404,
                  "No job or resource with this id."},
    ErrorCodeInfo{codes::kInfeasibleInput, "Infeasible input", 422,
                  "The request is well formed but physically impossible "
                  "(e.g. an arrival time shorter than the distance allows at "
                  "the maximum speed)."},
    ErrorCodeInfo{codes::kDeadlinePassed, "Deadline passed", 422,
                  "The request's deadline had already passed when it was "
                  "admitted or when its solve was about to start."},
    ErrorCodeInfo{codes::kQueueFull, "Queue full", 503,
                  "The job queue is at capacity; retry after the delay in "
                  "Retry-After."},
    ErrorCodeInfo{codes::kDraining, "Service draining", 503,
                  "The daemon is shutting down and admits no new jobs."},
    ErrorCodeInfo{codes::kNotImplemented, "Not implemented", 501,
                  "The feature (for instance a planned mission kind) is not "
                  "implemented in this build."},
    ErrorCodeInfo{codes::kIoError, "I/O error", 500,
                  "A file could not be read or written (command line)."},
    ErrorCodeInfo{codes::kInternal, "Internal error", 500,
                  "An unexpected failure inside vertiplan; a bug to report."},
};

}  // namespace

std::span<const ErrorCodeInfo> AllErrorCodes() { return kRegistry; }

const ErrorCodeInfo* FindErrorCode(std::string_view code) {
  for (const auto& e : kRegistry) {
    if (e.code == code) return &e;
  }
  return nullptr;
}

const ErrorCodeInfo& ErrorCodeOrInternal(std::string_view code) {
  const ErrorCodeInfo* e = FindErrorCode(code);
  return e != nullptr ? *e : *FindErrorCode(codes::kInternal);
}

}  // namespace vertiplan::api
