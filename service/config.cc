#include "service/config.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>
#include <variant>

namespace vertiplan::service {
namespace {

using Member = std::variant<std::string ServiceConfig::*, int ServiceConfig::*,
                            std::int64_t ServiceConfig::*,
                            double ServiceConfig::*, bool ServiceConfig::*>;

struct Field {
  const char* key;
  Member member;
};

// One table drives the file, environment and flag layers alike.
const std::vector<Field>& Fields() {
  static const std::vector<Field> fields = {
      {"listen", &ServiceConfig::listen},
      {"workers", &ServiceConfig::workers},
      {"http_threads", &ServiceConfig::http_threads},
      {"log_format", &ServiceConfig::log_format},
      {"log_level", &ServiceConfig::log_level},
      {"log_output", &ServiceConfig::log_output},
      {"queue_capacity", &ServiceConfig::queue_capacity},
      {"max_body_bytes", &ServiceConfig::max_body_bytes},
      {"max_wait_s", &ServiceConfig::max_wait_s},
      {"max_solve_s", &ServiceConfig::max_solve_s},
      {"retry_after_s", &ServiceConfig::retry_after_s},
      {"drain_timeout_s", &ServiceConfig::drain_timeout_s},
      {"job_ttl_s", &ServiceConfig::job_ttl_s},
      {"max_jobs", &ServiceConfig::max_jobs},
      {"warm_start_enabled", &ServiceConfig::warm_start_enabled},
      {"warm_start_capacity", &ServiceConfig::warm_start_capacity},
      {"warm_start_ttl_s", &ServiceConfig::warm_start_ttl_s},
      {"warm_start_snapshot", &ServiceConfig::warm_start_snapshot},
      {"warm_start_snapshot_path", &ServiceConfig::warm_start_snapshot_path},
  };
  return fields;
}

const Field* FindField(const std::string& key) {
  for (const auto& f : Fields()) {
    if (key == f.key) return &f;
  }
  return nullptr;
}

std::string Prefix(const std::string& origin, const std::string& key) {
  return origin + ": " + key + ": ";
}

bool ParseInt64(const std::string& text, std::int64_t* out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  long long v = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || end != text.c_str() + text.size()) return false;
  *out = v;
  return true;
}

bool ParseDouble(const std::string& text, double* out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || end != text.c_str() + text.size() || !std::isfinite(v)) {
    return false;
  }
  *out = v;
  return true;
}

bool ParseBool(const std::string& text, bool* out) {
  std::string t = text;
  std::transform(t.begin(), t.end(), t.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (t == "true" || t == "1" || t == "yes" || t == "on") {
    *out = true;
    return true;
  }
  if (t == "false" || t == "0" || t == "no" || t == "off") {
    *out = false;
    return true;
  }
  return false;
}

bool OneOf(const std::string& v, std::initializer_list<const char*> allowed) {
  for (const char* a : allowed) {
    if (v == a) return true;
  }
  return false;
}

// Splits "HOST:PORT"; false when malformed.
bool SplitListen(const std::string& listen, std::string* host, int* port) {
  auto colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0) return false;
  std::int64_t p = 0;
  if (!ParseInt64(listen.substr(colon + 1), &p) || p < 0 || p > 65535) {
    return false;
  }
  *host = listen.substr(0, colon);
  *port = static_cast<int>(p);
  return true;
}

}  // namespace

std::vector<std::string> ConfigKeys() {
  std::vector<std::string> keys;
  for (const auto& f : Fields()) keys.emplace_back(f.key);
  return keys;
}

std::string EnvName(const std::string& key) {
  std::string out = "VERTIPLAN_";
  for (char c : key) {
    out += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  return out;
}

std::string ApplyConfigText(const std::string& key, const std::string& text,
                            const std::string& origin, ServiceConfig* cfg) {
  const Field* f = FindField(key);
  if (f == nullptr) return origin + ": unknown key \"" + key + "\"";
  return std::visit(
      [&](auto member) -> std::string {
        using T = std::remove_reference_t<decltype(cfg->*member)>;
        if constexpr (std::is_same_v<T, std::string>) {
          cfg->*member = text;
        } else if constexpr (std::is_same_v<T, bool>) {
          bool v = false;
          if (!ParseBool(text, &v)) {
            return Prefix(origin, key) + "must be true or false (got \"" +
                   text + "\")";
          }
          cfg->*member = v;
        } else if constexpr (std::is_same_v<T, double>) {
          double v = 0;
          if (!ParseDouble(text, &v)) {
            return Prefix(origin, key) + "must be a number (got \"" + text +
                   "\")";
          }
          cfg->*member = v;
        } else {
          std::int64_t v = 0;
          if (!ParseInt64(text, &v) ||
              v < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
              v > static_cast<std::int64_t>(std::numeric_limits<T>::max())) {
            return Prefix(origin, key) + "must be an integer (got \"" + text +
                   "\")";
          }
          cfg->*member = static_cast<T>(v);
        }
        return "";
      },
      f->member);
}

std::string ApplyConfigJson(const nlohmann::json& j, const std::string& origin,
                            ServiceConfig* cfg) {
  if (!j.is_object()) return origin + ": must be a JSON object";
  for (const auto& [key, value] : j.items()) {
    const Field* f = FindField(key);
    if (f == nullptr) return origin + ": unknown key \"" + key + "\"";
    std::string err = std::visit(
        [&](auto member) -> std::string {
          using T = std::remove_reference_t<decltype(cfg->*member)>;
          if constexpr (std::is_same_v<T, std::string>) {
            if (!value.is_string()) {
              return Prefix(origin, key) + "must be a string (got " +
                     value.dump() + ")";
            }
            cfg->*member = value.get<std::string>();
          } else if constexpr (std::is_same_v<T, bool>) {
            if (!value.is_boolean()) {
              return Prefix(origin, key) + "must be true or false (got " +
                     value.dump() + ")";
            }
            cfg->*member = value.get<bool>();
          } else if constexpr (std::is_same_v<T, double>) {
            if (!value.is_number()) {
              return Prefix(origin, key) + "must be a number (got " +
                     value.dump() + ")";
            }
            cfg->*member = value.get<double>();
          } else {
            if (!value.is_number_integer() ||
                (value.is_number_unsigned() &&
                 value.get<std::uint64_t>() >
                     static_cast<std::uint64_t>(
                         std::numeric_limits<T>::max())) ||
                (!value.is_number_unsigned() &&
                 (value.get<std::int64_t>() < std::numeric_limits<T>::min() ||
                  value.get<std::int64_t>() >
                      static_cast<std::int64_t>(
                          std::numeric_limits<T>::max())))) {
              return Prefix(origin, key) + "must be an integer (got " +
                     value.dump() + ")";
            }
            cfg->*member = value.get<T>();
          }
          return "";
        },
        f->member);
    if (!err.empty()) return err;
  }
  return "";
}

std::string LoadConfig(const ConfigSources& sources, ServiceConfig* out) {
  if (sources.file) {
    std::ifstream in(*sources.file);
    std::string origin = "config file " + *sources.file;
    if (!in) return origin + ": cannot be read";
    std::stringstream ss;
    ss << in.rdbuf();
    auto j = nlohmann::json::parse(ss.str(), nullptr, false);
    if (j.is_discarded()) return origin + ": not valid JSON";
    std::string err = ApplyConfigJson(j, origin, out);
    if (!err.empty()) return err;
  }
  if (sources.getenv) {
    // Only known keys are read: other VERTIPLAN_* variables belong to scripts.
    for (const auto& f : Fields()) {
      std::string name = EnvName(f.key);
      const char* v = sources.getenv(name.c_str());
      if (v == nullptr) continue;
      std::string err = ApplyConfigText(f.key, v, "environment " + name, out);
      if (!err.empty()) return err;
    }
  }
  for (const auto& [key, text] : sources.flags) {
    std::string err = ApplyConfigText(key, text, "flag", out);
    if (!err.empty()) return err;
  }
  std::string err = out->Validate();
  return err.empty() ? "" : "config: " + err;
}

std::string ServiceConfig::Validate() const {
  std::string host;
  int port = 0;
  if (!SplitListen(listen, &host, &port)) {
    return "listen: must be HOST:PORT with PORT in 0..65535 (got \"" + listen +
           "\")";
  }
  auto range = [](const char* name, double v, double lo, double hi) {
    std::ostringstream os;
    if (!(v >= lo && v <= hi)) {
      os << name << ": must be in [" << lo << ", " << hi << "] (got " << v
         << ")";
    }
    return os.str();
  };
  for (std::string err : {
           range("workers", workers, 0, 1024),
           range("http_threads", http_threads, 1, 1024),
           range("queue_capacity", queue_capacity, 1, 1e6),
           range("max_body_bytes", static_cast<double>(max_body_bytes), 1024,
                 1e9),
           range("max_wait_s", max_wait_s, 0, 3600),
           range("max_solve_s", max_solve_s, 0.001, 86400),
           range("retry_after_s", retry_after_s, 1, 3600),
           range("drain_timeout_s", drain_timeout_s, 0, 3600),
           range("job_ttl_s", job_ttl_s, 1, 7 * 86400),
           range("max_jobs", max_jobs, 1, 1e7),
           range("warm_start_capacity", warm_start_capacity, 1, 1e5),
           range("warm_start_ttl_s", warm_start_ttl_s, 1, 30 * 86400),
       }) {
    if (!err.empty()) return err;
  }
  if (!OneOf(log_format, {"json", "human"})) {
    return "log_format: must be \"json\" or \"human\" (got \"" + log_format +
           "\")";
  }
  if (!OneOf(log_level,
             {"trace", "debug", "info", "warn", "error", "critical", "off"})) {
    return "log_level: must be one of trace, debug, info, warn, error, "
           "critical, off (got \"" +
           log_level + "\")";
  }
  if (!OneOf(log_output, {"stdout", "stderr"})) {
    return "log_output: must be \"stdout\" or \"stderr\" (got \"" + log_output +
           "\")";
  }
  if (warm_start_snapshot && warm_start_snapshot_path.empty()) {
    return "warm_start_snapshot_path: must be set when warm_start_snapshot "
           "is true";
  }
  return "";
}

nlohmann::json ServiceConfig::ToJson() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : Fields()) {
    std::visit([&](auto member) { j[f.key] = this->*member; }, f.member);
  }
  return j;
}

std::string ServiceConfig::ListenHost() const {
  std::string host;
  int port = 0;
  SplitListen(listen, &host, &port);
  return host;
}

int ServiceConfig::ListenPort() const {
  std::string host;
  int port = -1;
  SplitListen(listen, &host, &port);
  return port;
}

int ServiceConfig::EffectiveWorkers() const {
  if (workers > 0) return workers;
  unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

}  // namespace vertiplan::service
