#pragma once

// Small helpers for tests that talk HTTP to a daemon on 127.0.0.1.
#include <httplib.h>

#include <chrono>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

namespace vertiplan::service::testing {

inline nlohmann::json Body(const httplib::Result& r) {
  return nlohmann::json::parse(r->body, nullptr, false);
}

inline std::unique_ptr<httplib::Client> Connect(int port) {
  auto c = std::make_unique<httplib::Client>("127.0.0.1", port);
  c->set_read_timeout(30, 0);
  c->set_connection_timeout(5, 0);
  return c;
}

inline httplib::Result PostJson(httplib::Client& c, const nlohmann::json& j,
                                httplib::Headers headers = {}) {
  return c.Post("/v1/plans", headers, j.dump(), "application/json");
}

// Polls GET /v1/plans/{id} until the job is terminal (bounded).
inline nlohmann::json PollUntilDone(httplib::Client& c, const std::string& id,
                                    int limit_ms = 30000) {
  auto until =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(limit_ms);
  nlohmann::json last;
  while (std::chrono::steady_clock::now() < until) {
    auto r = c.Get("/v1/plans/" + id);
    if (r && r->status == 200) {
      last = Body(r);
      std::string s = last.value("state", "");
      if (s != "queued" && s != "running") return last;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return last;
}

// Prometheus text -> {"name{labels}": value}; comments skipped.
inline std::map<std::string, double> ParseMetrics(const std::string& text) {
  std::map<std::string, double> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    auto sp = line.rfind(' ');
    if (sp == std::string::npos) continue;
    out[line.substr(0, sp)] = std::stod(line.substr(sp + 1));
  }
  return out;
}

inline double Metric(const std::map<std::string, double>& m,
                     const std::string& series) {
  auto it = m.find(series);
  return it == m.end() ? 0.0 : it->second;
}

}  // namespace vertiplan::service::testing
