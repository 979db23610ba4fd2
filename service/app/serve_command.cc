// `vertiplan serve`: the planning daemon in the foreground.
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "service/api_pipeline.h"
#include "service/app/commands.h"
#include "service/daemon.h"
#include "service/logging.h"
#include "service/serve_cli.h"
#include "service/signal_thread.h"

namespace vertiplan::app {
namespace {

int RunServe(const service::ServeFlags& flags) {
  // Before any thread exists, so every thread inherits the blocked mask and
  // only the signal thread ever sees SIGTERM/SIGINT.
  service::SignalThread signals;

  service::ConfigSources sources;
  if (!flags.config_file.empty()) sources.file = flags.config_file;
  sources.getenv = [](const char* name) { return std::getenv(name); };
  std::string err = flags.Collect(&sources.flags);
  service::ServiceConfig config;
  if (err.empty()) err = service::LoadConfig(sources, &config);
  if (!err.empty()) {
    std::cerr << "vertiplan serve: " << err << "\n";
    return 2;
  }
  if (flags.check_config) {
    std::cout << config.ToJson().dump(2) << "\n";
    std::cerr << "vertiplan serve: configuration is valid\n";
    return 0;
  }
  service::logging::Configure(config.log_format, config.log_level,
                              config.log_output);
  service::logging::Info("effective configuration",
                         {{"config", config.ToJson()}});

  service::Daemon daemon(config, std::make_shared<service::ApiPipeline>());
  err = daemon.Start();
  if (!err.empty()) {
    service::logging::Error("start-up failed", {{"error", err}});
    service::logging::Shutdown();
    std::cerr << "vertiplan serve: " << err << "\n";
    return 1;
  }
  signals.Start([&daemon](int sig) {
    service::logging::Info("signal received",
                           {{"signal", sig == SIGTERM ? "SIGTERM" : "SIGINT"}});
    daemon.Shutdown(sig == SIGTERM ? "SIGTERM" : "SIGINT");
  });
  daemon.Wait();
  signals.Stop();
  service::logging::Shutdown();
  return 0;
}

}  // namespace

void RegisterServeCommand(CLI::App& app, CommandRegistry& registry) {
  auto* sub = app.add_subcommand(
      "serve", "run the planning daemon (HTTP/JSON on 127.0.0.1:8080)");
  // Lives as long as the process: CLI11 writes into it while parsing.
  static service::ServeFlags serve_flags;
  auto* flags = &serve_flags;
  service::AddServeFlags(sub, flags);
  registry.Add(sub, [flags] { return RunServe(*flags); });
}

}  // namespace vertiplan::app
