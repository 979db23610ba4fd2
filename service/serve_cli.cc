#include "service/serve_cli.h"

namespace vertiplan::service {
namespace {

struct FlagSpec {
  const char* flag;
  const char* key;
  const char* help;
};

// Config keys with a dedicated flag; every key is reachable with --set.
constexpr FlagSpec kFlags[] = {
    {"--listen", "listen", "HOST:PORT to bind (default 127.0.0.1:8080)"},
    {"--workers", "workers", "solver worker threads (0 = number of cores)"},
    {"--http-threads", "http_threads", "HTTP connection threads"},
    {"--log-format", "log_format", "json | human"},
    {"--log-level", "log_level",
     "trace | debug | info | warn | error | critical | off"},
    {"--log-output", "log_output", "stdout | stderr"},
    {"--queue-capacity", "queue_capacity", "jobs that may wait for a worker"},
    {"--max-body-bytes", "max_body_bytes", "largest request body (413 above)"},
    {"--max-wait", "max_wait_s", "upper bound of Prefer: wait=N, seconds"},
    {"--max-solve", "max_solve_s", "solve budget without a deadline, seconds"},
    {"--drain-timeout", "drain_timeout_s",
     "seconds for jobs to finish on SIGTERM before they are cancelled"},
    {"--job-ttl", "job_ttl_s", "seconds a finished job stays queryable"},
    {"--warm-start", "warm_start_enabled", "true | false: warm-start cache"},
    {"--warm-start-snapshot", "warm_start_snapshot",
     "true | false: save the cache on shutdown, reload at start"},
    {"--warm-start-snapshot-path", "warm_start_snapshot_path", "snapshot file"},
};

}  // namespace

void AddServeFlags(CLI::App* sub, ServeFlags* flags) {
  sub->add_option("-c,--config", flags->config_file,
                  "JSON config file (keys as in docs/service.md)");
  sub->add_flag("--check-config", flags->check_config,
                "validate the effective configuration, print it and exit");
  sub->add_flag("--print-config", flags->print_config,
                "log the effective configuration at start-up");
  flags->values.reserve(std::size(kFlags));
  for (const auto& f : kFlags) {
    flags->values.emplace_back(f.key, "");
  }
  for (std::size_t i = 0; i < std::size(kFlags); ++i) {
    CLI::Option* opt = sub->add_option(kFlags[i].flag, flags->values[i].second,
                                       kFlags[i].help);
    flags->options.emplace_back(kFlags[i].key, opt);
  }
  sub->add_option("--set", flags->sets,
                  "KEY=VALUE for any config key (repeatable)");
}

std::string ServeFlags::Collect(
    std::vector<std::pair<std::string, std::string>>* out) const {
  for (std::size_t i = 0; i < options.size(); ++i) {
    if (options[i].second->count() > 0) {
      out->emplace_back(options[i].first, values[i].second);
    }
  }
  for (const auto& s : sets) {
    auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      return "--set: expected KEY=VALUE (got \"" + s + "\")";
    }
    out->emplace_back(s.substr(0, eq), s.substr(eq + 1));
  }
  return "";
}

}  // namespace vertiplan::service
