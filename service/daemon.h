#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "service/config.h"
#include "service/service_context.h"

namespace httplib {
class Server;
}

namespace vertiplan::service {

// The planning daemon: HTTP transport, scheduler with its worker pool, job
// store, warm-start cache, metrics. Start() binds and starts every thread;
// Shutdown() drains and stops them (from any thread, e.g. the signal
// thread); Wait() blocks until Shutdown() has finished.
class Daemon {
 public:
  Daemon(ServiceConfig config, std::shared_ptr<const Pipeline> pipeline);
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  // "" on success, else why it could not start (e.g. the port is taken).
  std::string Start();
  // The bound port (useful with listen port 0).
  int port() const { return port_; }
  // Readiness goes false, intake stops (503), queued and running jobs get
  // drain_timeout_s to finish, the rest is cancelled, HTTP stops.
  void Shutdown(const std::string& reason = "shutdown");
  void Wait();

  ServiceContext& context() { return *ctx_; }

 private:
  ServiceConfig config_;
  std::unique_ptr<ServiceContext> ctx_;
  std::unique_ptr<httplib::Server> server_;
  std::thread http_thread_;
  std::thread housekeeping_thread_;
  int port_ = -1;
  bool started_ = false;

  std::mutex mu_;
  std::condition_variable cv_;
  bool shutdown_started_ = false;
  bool stopped_ = false;
  std::atomic<bool> housekeeping_stop_{false};
};

}  // namespace vertiplan::service
