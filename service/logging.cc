#include "service/logging.h"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <ctime>
#include <memory>
#include <mutex>

namespace vertiplan::service::logging {
namespace {

struct State {
  std::mutex mu;
  std::shared_ptr<spdlog::logger> logger;
  bool json = true;
};

State& GetState() {
  static State* s = new State();  // never destroyed: usable during exit
  return *s;
}

const char* LevelName(Level l) {
  switch (l) {
    case Level::kTrace:
      return "trace";
    case Level::kDebug:
      return "debug";
    case Level::kInfo:
      return "info";
    case Level::kWarn:
      return "warn";
    case Level::kError:
      return "error";
    case Level::kCritical:
      return "critical";
    case Level::kOff:
      return "off";
  }
  return "info";
}

spdlog::level::level_enum ToSpd(Level l) {
  switch (l) {
    case Level::kTrace:
      return spdlog::level::trace;
    case Level::kDebug:
      return spdlog::level::debug;
    case Level::kInfo:
      return spdlog::level::info;
    case Level::kWarn:
      return spdlog::level::warn;
    case Level::kError:
      return spdlog::level::err;
    case Level::kCritical:
      return spdlog::level::critical;
    case Level::kOff:
      return spdlog::level::off;
  }
  return spdlog::level::info;
}

std::string UtcNow() {
  auto now = std::chrono::system_clock::now();
  std::time_t t = std::chrono::system_clock::to_time_t(now);
  auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                now.time_since_epoch())
                .count() %
            1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms));
  return out;
}

std::shared_ptr<spdlog::logger> MakeLogger(std::string_view output,
                                           Level level) {
  std::shared_ptr<spdlog::sinks::sink> sink;
  if (output == "stderr") {
    sink = std::make_shared<spdlog::sinks::stderr_sink_mt>();
  } else {
    sink = std::make_shared<spdlog::sinks::stdout_sink_mt>();
  }
  auto logger = std::make_shared<spdlog::logger>("vertiplan", sink);
  // Lines are complete (timestamp included) before they reach spdlog.
  logger->set_pattern("%v", spdlog::pattern_time_type::utc);
  logger->set_level(ToSpd(level));
  // Every line reaches the pipe at once: scripts and tests read it live.
  logger->flush_on(spdlog::level::trace);
  return logger;
}

}  // namespace

bool ParseLevel(std::string_view text, Level* out) {
  for (Level l : {Level::kTrace, Level::kDebug, Level::kInfo, Level::kWarn,
                  Level::kError, Level::kCritical, Level::kOff}) {
    if (text == LevelName(l)) {
      *out = l;
      return true;
    }
  }
  return false;
}

void Configure(std::string_view format, std::string_view level,
               std::string_view output) {
  Level l = Level::kInfo;
  ParseLevel(level, &l);
  auto logger = MakeLogger(output, l);
  State& s = GetState();
  std::lock_guard<std::mutex> lock(s.mu);
  s.logger = std::move(logger);
  s.json = format != "human";
}

std::string FormatLine(bool json, Level level, std::string_view msg,
                       const nlohmann::json& fields) {
  if (json) {
    nlohmann::json j = nlohmann::json::object();
    j["ts"] = UtcNow();
    j["level"] = LevelName(level);
    j["msg"] = msg;
    if (fields.is_object()) {
      for (const auto& [k, v] : fields.items()) j[k] = v;
    }
    // Invalid UTF-8 from clients must not throw inside the logger.
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  std::string line = UtcNow();
  line += ' ';
  line += LevelName(level);
  line.append(line.size() < 30 ? 30 - line.size() : 1, ' ');
  line += msg;
  if (fields.is_object()) {
    for (const auto& [k, v] : fields.items()) {
      line += ' ';
      line += k;
      line += '=';
      line += v.is_string() ? v.get<std::string>()
                            : v.dump(-1, ' ', false,
                                     nlohmann::json::error_handler_t::replace);
    }
  }
  return line;
}

void Log(Level level, std::string_view msg, const nlohmann::json& fields) {
  std::shared_ptr<spdlog::logger> logger;
  bool json = true;
  {
    State& s = GetState();
    std::lock_guard<std::mutex> lock(s.mu);
    if (!s.logger) s.logger = MakeLogger("stderr", Level::kInfo);
    logger = s.logger;
    json = s.json;
  }
  if (!logger->should_log(ToSpd(level))) return;
  logger->log(ToSpd(level), "{}", FormatLine(json, level, msg, fields));
}

void Shutdown() {
  State& s = GetState();
  std::lock_guard<std::mutex> lock(s.mu);
  if (s.logger) s.logger->flush();
  s.logger.reset();
  spdlog::shutdown();
}

}  // namespace vertiplan::service::logging
