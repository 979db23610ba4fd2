#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace vertiplan::service::logging {

enum class Level { kTrace, kDebug, kInfo, kWarn, kError, kCritical, kOff };

// Parses "trace".."off"; false when unknown.
bool ParseLevel(std::string_view text, Level* out);

// Replaces the process logger. format "json" writes one JSON object per line
// {"ts","level","msg",...fields}; "human" writes
// "2026-12-14T16:40:00.123Z info  msg key=value ...". output "stdout" or
// "stderr". Safe to call before any other thread starts.
void Configure(std::string_view format, std::string_view level,
               std::string_view output);

// Formats one line without writing it (tests, and the writer below).
std::string FormatLine(bool json, Level level, std::string_view msg,
                       const nlohmann::json& fields);

// Writes one line when level is enabled. fields is an object of extra keys
// (request_id, site, mission, duration_ms, outcome, ...). Thread-safe.
void Log(Level level, std::string_view msg,
         const nlohmann::json& fields = nlohmann::json::object());

inline void Info(std::string_view msg,
                 const nlohmann::json& f = nlohmann::json::object()) {
  Log(Level::kInfo, msg, f);
}
inline void Warn(std::string_view msg,
                 const nlohmann::json& f = nlohmann::json::object()) {
  Log(Level::kWarn, msg, f);
}
inline void Error(std::string_view msg,
                  const nlohmann::json& f = nlohmann::json::object()) {
  Log(Level::kError, msg, f);
}
inline void Debug(std::string_view msg,
                  const nlohmann::json& f = nlohmann::json::object()) {
  Log(Level::kDebug, msg, f);
}

// Flushes and releases spdlog (call once at exit).
void Shutdown();

}  // namespace vertiplan::service::logging
