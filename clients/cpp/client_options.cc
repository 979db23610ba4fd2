#include "clients/cpp/client_options.h"

#include <cstdlib>

namespace vertiplan::client {

std::string DefaultUrl() {
  const char* env = std::getenv("VERTIPLAN_URL");
  if (env != nullptr && *env != '\0') return env;
  return "http://127.0.0.1:8080";
}

std::string ClientOptions::Validate() const {
  const bool http = url.rfind("http://", 0) == 0;
  const bool https = url.rfind("https://", 0) == 0;
  if (!http && !https) {
    return "url: must start with http:// or https:// (got \"" + url + "\")";
  }
  const std::string rest = url.substr(http ? 7 : 8);
  if (rest.empty() || rest.front() == '/' || rest.front() == ':') {
    return "url: needs a host (got \"" + url + "\")";
  }
  const auto slash = rest.find('/');
  if (slash != std::string::npos && slash + 1 != rest.size()) {
    return "url: must not carry a path (got \"" + url + "\")";
  }
  if (connect_timeout_s <= 0) return "connect_timeout_s: must be > 0";
  if (read_timeout_s <= 0) return "read_timeout_s: must be > 0";
  return "";
}

std::string WaitOptions::Validate() const {
  if (!(initial_interval_s > 0.0)) return "initial_interval_s: must be > 0";
  if (!(backoff_factor >= 1.0)) return "backoff_factor: must be >= 1";
  if (!(max_interval_s >= initial_interval_s)) {
    return "max_interval_s: must be >= initial_interval_s";
  }
  if (!(timeout_s > 0.0)) return "timeout_s: must be > 0";
  return "";
}

}  // namespace vertiplan::client
