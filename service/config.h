#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace vertiplan::service {

// Effective configuration of `vertiplan serve`. Sources, later wins:
// these defaults < JSON file (--config) < VERTIPLAN_<KEY> environment <
// command-line flags. Keys are the member names below (docs/service.md).
struct ServiceConfig {
  // HOST:PORT to bind. Port 0 picks a free port (logged at start-up).
  std::string listen = "127.0.0.1:8080";
  // Solver worker threads; 0 = number of cores.
  int workers = 0;
  // cpp-httplib connection threads (each serves one keep-alive connection).
  int http_threads = 8;
  // "json" (one object per line) or "human".
  std::string log_format = "json";
  // trace | debug | info | warn | error | critical | off
  std::string log_level = "info";
  // "stdout" or "stderr".
  std::string log_output = "stdout";
  // Jobs waiting for a worker; a full queue answers 503 + Retry-After.
  int queue_capacity = 64;
  // Request bodies above this are answered 413.
  std::int64_t max_body_bytes = 1 << 20;
  // Upper bound for `Prefer: wait=N`.
  double max_wait_s = 30.0;
  // Solve budget when the request carries no deadline (and its upper bound).
  double max_solve_s = 120.0;
  // Value of Retry-After on 503.
  int retry_after_s = 1;
  // On SIGTERM/SIGINT: time for queued and running jobs to finish before
  // the rest is cancelled.
  double drain_timeout_s = 10.0;
  // Finished jobs stay queryable this long.
  double job_ttl_s = 600.0;
  // Most jobs kept; the oldest finished ones go first.
  int max_jobs = 10000;
  // Warm-start cache of converged results, per site.
  bool warm_start_enabled = true;
  int warm_start_capacity = 32;  // entries per site
  double warm_start_ttl_s = 3600.0;
  // Snapshot the cache to this file on shutdown and reload it at start.
  bool warm_start_snapshot = false;
  std::string warm_start_snapshot_path = "vertiplan-warmstart.json";

  // "" or a message naming the bad field and the rule.
  std::string Validate() const;
  nlohmann::json ToJson() const;

  // Parsed `listen`; valid only when Validate() is "".
  std::string ListenHost() const;
  int ListenPort() const;
  // workers with 0 resolved to the number of cores.
  int EffectiveWorkers() const;
};

// Where the layers of a configuration come from.
struct ConfigSources {
  std::optional<std::string> file;  // JSON file path
  // Environment lookup (nullptr when unset); std::getenv in production.
  std::function<const char*(const char*)> getenv;
  // Flag values as key -> text, in the order given.
  std::vector<std::pair<std::string, std::string>> flags;
};

// Merges the layers into *out (which starts from defaults) and validates.
// Returns "" or an error naming the source and field, e.g.
// "config file a.json: unknown key \"queue_capacty\"".
std::string LoadConfig(const ConfigSources& sources, ServiceConfig* out);

// Single layers, for tests and LoadConfig.
std::string ApplyConfigJson(const nlohmann::json& j, const std::string& origin,
                            ServiceConfig* cfg);
std::string ApplyConfigText(const std::string& key, const std::string& text,
                            const std::string& origin, ServiceConfig* cfg);
// Every key, in declaration order.
std::vector<std::string> ConfigKeys();
// "queue_capacity" -> "VERTIPLAN_QUEUE_CAPACITY"
std::string EnvName(const std::string& key);

}  // namespace vertiplan::service
