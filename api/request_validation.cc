#include "api/request_validation.h"

#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <string_view>

#include "api/error_codes.h"
#include "api/json_pointer.h"
#include "api/mission_kinds.h"
#include "api/plan_codec.h"
#include "api/request_limits.h"
#include "api/rfc3339.h"

namespace vertiplan::api {
namespace {

using nlohmann::json;

constexpr std::array<std::string_view, 8> kTopLevelFields = {
    "request_id", "site_id",  "vehicle",  "mission",
    "solver",     "priority", "deadline", "timeout_ms"};

std::string TypeName(const json& v) {
  if (v.is_number_integer()) return "integer";
  if (v.is_number_float()) return "number";
  return v.type_name();
}

void Add(ValidationErrors* errors, std::string pointer, std::string_view code,
         std::string message) {
  errors->push_back(
      {std::move(pointer), std::string(code), std::move(message)});
}

// A client string quoted in a message: at most 64 bytes, cut on a UTF-8
// boundary so the message stays valid UTF-8.
std::string Echo(std::string_view s) {
  constexpr std::size_t kMax = 64;
  if (s.size() <= kMax) return std::string(s);
  std::size_t cut = kMax;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  return std::string(s.substr(0, cut)) + "...";
}

bool IdChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
         (c >= '0' && c <= '9') || c == '.' || c == '_' || c == ':' || c == '-';
}

bool KindChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}

// A string member: type, length in [1, max], and charset. Returns the
// string when it is well-typed (even if too long or badly formatted) so
// later checks can still use it.
const std::string* CheckIdString(const json& obj, std::string_view name,
                                 std::size_t max_len, bool (*charset)(char),
                                 std::string_view charset_rule,
                                 ValidationErrors* errors) {
  const std::string pointer = AppendPointer("", name);
  const json& v = obj.at(std::string(name));
  if (!v.is_string()) {
    Add(errors, pointer, codes::kWrongType,
        "must be a string (got " + TypeName(v) + ")");
    return nullptr;
  }
  const auto& s = v.get_ref<const std::string&>();
  if (s.empty() || s.size() > max_len) {
    Add(errors, pointer, codes::kOutOfRange,
        "length must be in [1, " + std::to_string(max_len) + "] (got " +
            std::to_string(s.size()) + ")");
    return &s;
  }
  for (char c : s) {
    if (!charset(c)) {
      Add(errors, pointer, codes::kInvalidFormat,
          "must contain only " + std::string(charset_rule));
      break;
    }
  }
  return &s;
}

// An integer member in [lo, hi]; JSON Schema's "integer" admits 3.0, so
// does this.
void CheckInteger(const json& v, const std::string& pointer, std::int64_t lo,
                  std::int64_t hi, ValidationErrors* errors) {
  const std::string range =
      "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (v.is_number_unsigned()) {
    // Parsed non-negative literals arrive as unsigned; check both bounds.
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(hi) ||
        (lo > 0 && u < static_cast<std::uint64_t>(lo))) {
      Add(errors, pointer, codes::kOutOfRange,
          "must be an integer in " + range + " (got " + std::to_string(u) +
              ")");
    }
    return;
  }
  if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if (i < lo || i > hi) {
      Add(errors, pointer, codes::kOutOfRange,
          "must be an integer in " + range + " (got " + std::to_string(i) +
              ")");
    }
    return;
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (std::isfinite(d) && d == std::floor(d)) {
      if (d < static_cast<double>(lo) || d > static_cast<double>(hi)) {
        Add(errors, pointer, codes::kOutOfRange,
            "must be an integer in " + range + " (got " + v.dump() + ")");
      }
      return;
    }
  }
  Add(errors, pointer, codes::kWrongType,
      "must be an integer in " + range + " (got " + TypeName(v) +
          (v.is_number() ? " " + v.dump() : std::string()) + ")");
}

void CheckSolver(const json& solver, ValidationErrors* errors) {
  const std::string base = "/solver";
  if (!solver.is_object()) {
    Add(errors, base, codes::kWrongType,
        "must be an object (got " + TypeName(solver) + ")");
    return;
  }
  if (auto it = solver.find("method"); it != solver.end()) {
    Method m{};
    if (!it->is_string()) {
      Add(errors, base + "/method", codes::kWrongType,
          "must be a string, one of scp | nlp | auto (got " + TypeName(*it) +
              ")");
    } else if (!FromString(it->get_ref<const std::string&>(), &m)) {
      Add(errors, base + "/method", codes::kInvalidValue,
          "must be one of scp | nlp | auto (got \"" +
              Echo(it->get_ref<const std::string&>()) + "\")");
    }
  }
  if (auto it = solver.find("max_iterations"); it != solver.end()) {
    CheckInteger(*it, base + "/max_iterations", limits::kMinMaxIterations,
                 limits::kMaxMaxIterations, errors);
  }
  if (auto it = solver.find("tolerance"); it != solver.end()) {
    if (!it->is_number()) {
      Add(errors, base + "/tolerance", codes::kWrongType,
          "must be a number in (0, 1] (got " + TypeName(*it) + ")");
    } else {
      const double t = it->get<double>();
      if (!(t > 0.0) || t > limits::kMaxTolerance) {
        Add(errors, base + "/tolerance", codes::kOutOfRange,
            "must be a number in (0, 1] (got " + it->dump() + ")");
      }
    }
  }
  // Other members are method-specific options; the mission handler (which
  // sees the whole request) validates those it reads.
}

void CheckDeadline(const json& request, ValidationErrors* errors) {
  const auto d = request.find("deadline");
  const auto t = request.find("timeout_ms");
  if (d != request.end()) {
    if (!d->is_string()) {
      Add(errors, "/deadline", codes::kWrongType,
          "must be an RFC 3339 UTC timestamp string (got " + TypeName(*d) +
              ")");
    } else {
      const auto& s = d->get_ref<const std::string&>();
      if (s.size() > limits::kMaxDeadlineLength) {
        Add(errors, "/deadline", codes::kOutOfRange,
            "length must be at most " +
                std::to_string(limits::kMaxDeadlineLength) + " (got " +
                std::to_string(s.size()) + ")");
      } else if (!ParseRfc3339Utc(s)) {
        Add(errors, "/deadline", codes::kInvalidFormat,
            "must be an RFC 3339 UTC timestamp like "
            "\"2026-12-14T18:45:00Z\" (got \"" +
                s + "\")");
      }
    }
  }
  if (t != request.end()) {
    CheckInteger(*t, "/timeout_ms", limits::kMinTimeoutMs,
                 limits::kMaxTimeoutMs, errors);
  }
  if (d != request.end() && t != request.end()) {
    Add(errors, "/timeout_ms", codes::kMutuallyExclusive,
        "deadline and timeout_ms are mutually exclusive: give one");
  }
}

// Returns the kind when mission is an object with a well-formed kind.
const std::string* CheckMission(const json& request, ValidationErrors* errors) {
  const auto it = request.find("mission");
  if (it == request.end()) {
    Add(errors, "/mission", codes::kRequired,
        "required: an object with a \"kind\" and its parameters");
    return nullptr;
  }
  if (!it->is_object()) {
    Add(errors, "/mission", codes::kWrongType,
        "must be an object (got " + TypeName(*it) + ")");
    return nullptr;
  }
  const auto k = it->find("kind");
  if (k == it->end()) {
    Add(errors, "/mission/kind", codes::kRequired,
        "required: the mission kind, e.g. \"cruise_descent\"");
    return nullptr;
  }
  if (!k->is_string()) {
    Add(errors, "/mission/kind", codes::kWrongType,
        "must be a string (got " + TypeName(*k) + ")");
    return nullptr;
  }
  const auto& s = k->get_ref<const std::string&>();
  if (s.empty() || s.size() > limits::kMaxMissionKindLength) {
    Add(errors, "/mission/kind", codes::kOutOfRange,
        "length must be in [1, " +
            std::to_string(limits::kMaxMissionKindLength) + "] (got " +
            std::to_string(s.size()) + ")");
    return nullptr;
  }
  for (char c : s) {
    if (!KindChar(c)) {
      Add(errors, "/mission/kind", codes::kInvalidFormat,
          "must contain only lower-case letters, digits and '_'");
      return nullptr;
    }
  }
  return &s;
}

std::string KnownKindsList(const MissionCatalog& missions) {
  std::string out;
  for (const MissionHandler* h : missions.All()) {
    if (!out.empty()) out += ", ";
    out += h->kind();
  }
  return out.empty() ? "none in this build" : out;
}

}  // namespace

bool IsValidRequestId(std::string_view id) {
  if (id.empty() || id.size() > limits::kMaxRequestIdLength) return false;
  for (char c : id) {
    if (!IdChar(c)) return false;
  }
  return true;
}

void ValidateEnvelope(const json& request, ValidationErrors* errors) {
  if (!request.is_object()) {
    Add(errors, "", codes::kWrongType,
        "the request must be a JSON object (got " + TypeName(request) + ")");
    return;
  }
  for (const auto& [key, value] : request.items()) {
    bool known = false;
    for (auto f : kTopLevelFields) known = known || (f == key);
    if (!known) {
      Add(errors, AppendPointer("", key), codes::kUnknownField,
          "unknown member \"" + Echo(key) +
              "\"; the v1 request allows request_id, site_id, vehicle, "
              "mission, solver, priority, deadline, timeout_ms");
    }
  }
  if (request.contains("request_id")) {
    CheckIdString(request, "request_id", limits::kMaxRequestIdLength, IdChar,
                  "letters, digits and . _ : -", errors);
  }
  if (request.contains("site_id")) {
    CheckIdString(request, "site_id", limits::kMaxSiteIdLength, IdChar,
                  "letters, digits and . _ : -", errors);
  } else {
    Add(errors, "/site_id", codes::kRequired,
        "required: the vertiport or runway id, e.g. \"EDDF-25R\"");
  }
  if (request.contains("vehicle")) {
    CheckIdString(request, "vehicle", limits::kMaxVehicleLength, IdChar,
                  "letters, digits and . _ : -", errors);
  } else {
    Add(errors, "/vehicle", codes::kRequired,
        "required: the vehicle model, e.g. \"ehang184\"");
  }
  CheckMission(request, errors);
  if (auto it = request.find("solver"); it != request.end()) {
    CheckSolver(*it, errors);
  }
  if (auto it = request.find("priority"); it != request.end()) {
    CheckInteger(*it, "/priority", limits::kMinPriority, limits::kMaxPriority,
                 errors);
  }
  CheckDeadline(request, errors);
}

void ValidatePlanRequest(const json& request, ValidationErrors* errors,
                         const MissionCatalog& missions) {
  ValidateEnvelope(request, errors);
  if (!request.is_object()) return;
  const auto mission = request.find("mission");
  if (mission == request.end() || !mission->is_object()) return;
  const auto kind = mission->find("kind");
  if (kind == mission->end() || !kind->is_string()) return;
  const auto& s = kind->get_ref<const std::string&>();
  // A malformed kind was reported by ValidateEnvelope already.
  if (s.empty() || s.size() > limits::kMaxMissionKindLength) return;
  for (char c : s) {
    if (!KindChar(c)) return;
  }
  if (const MissionHandler* h = missions.Find(s)) {
    // Transports call this on their own threads: a handler bug must come
    // back as an error, never as an exception.
    try {
      h->Validate(request, errors);
    } catch (const std::exception& e) {
      Add(errors, "/mission", codes::kInternal,
          "validation of mission \"" + s + "\" failed: " + e.what());
    } catch (...) {
      Add(errors, "/mission", codes::kInternal,
          "validation of mission \"" + s + "\" failed");
    }
    return;
  }
  if (IsDocumentedMissionKind(s)) {
    Add(errors, "/mission/kind", codes::kNotImplemented,
        "mission kind \"" + s +
            "\" is documented but not implemented in this build (known "
            "kinds: " +
            KnownKindsList(missions) + ")");
  } else {
    Add(errors, "/mission/kind", codes::kUnknownMissionKind,
        "unknown mission kind \"" + s +
            "\"; known kinds: " + KnownKindsList(missions));
  }
}

}  // namespace vertiplan::api
