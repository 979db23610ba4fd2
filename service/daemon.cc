#include "service/daemon.h"

#include <httplib.h>
#include <sys/socket.h>

#include "service/http_routes.h"
#include "service/logging.h"

namespace vertiplan::service {

Daemon::Daemon(ServiceConfig config, std::shared_ptr<const Pipeline> pipeline)
    : config_(config),
      ctx_(std::make_unique<ServiceContext>(std::move(config),
                                            std::move(pipeline))) {}

Daemon::~Daemon() {
  if (started_) Shutdown("destroyed");
  Wait();
}

std::string Daemon::Start() {
  if (started_) return "already started";
  if (config_.warm_start_enabled && config_.warm_start_snapshot) {
    std::size_t loaded = 0;
    std::string err =
        ctx_->cache.LoadSnapshot(config_.warm_start_snapshot_path, &loaded);
    if (!err.empty()) {
      logging::Warn("warm-start snapshot ignored", {{"error", err}});
    } else {
      logging::Info(
          "warm-start snapshot loaded",
          {{"path", config_.warm_start_snapshot_path}, {"entries", loaded}});
    }
  }

  server_ = std::make_unique<httplib::Server>();
  int threads = config_.http_threads;
  server_->new_task_queue = [threads] {
    return new httplib::ThreadPool(static_cast<std::size_t>(threads));
  };
  server_->set_payload_max_length(
      static_cast<std::size_t>(config_.max_body_bytes));
  server_->set_read_timeout(5, 0);
  server_->set_write_timeout(5, 0);
  server_->set_keep_alive_timeout(2);
  // httplib's default sets SO_REUSEPORT, which would let a second daemon
  // share the port silently; SO_REUSEADDR alone makes that an error.
  server_->set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  InstallHttpRoutes(*server_, *ctx_);

  std::string host = config_.ListenHost();
  int want = config_.ListenPort();
  if (want == 0) {
    port_ = server_->bind_to_any_port(host);
  } else {
    port_ = server_->bind_to_port(host, want) ? want : -1;
  }
  if (port_ < 0) {
    server_.reset();
    return "cannot listen on " + config_.listen +
           " (address in use or not local?)";
  }

  ctx_->scheduler.Start();
  started_ = true;
  http_thread_ = std::thread([this] {
    if (!server_->listen_after_bind()) {
      logging::Error("http server stopped with an error");
    }
  });
  // stop() only works once the accept loop runs (no wait_until_ready in
  // 0.11), so make sure it does before anyone can call Shutdown().
  for (int i = 0; i < 500 && !server_->is_running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  housekeeping_thread_ = std::thread([this] {
    int tick = 0;
    while (!housekeeping_stop_.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      ctx_->scheduler.ExpireQueued();
      if (++tick % 20 == 0) {
        ctx_->store.Purge(std::chrono::steady_clock::now());
        ctx_->cache.PurgeExpired();
      }
    }
  });
  logging::Info("listening",
                {{"address", "http://" + host + ":" + std::to_string(port_)},
                 {"host", host},
                 {"port", port_},
                 {"workers", config_.EffectiveWorkers()},
                 {"http_threads", config_.http_threads},
                 {"queue_capacity", config_.queue_capacity}});
  return "";
}

void Daemon::Shutdown(const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!started_ || shutdown_started_) return;
    shutdown_started_ = true;
  }
  ctx_->draining.store(true);
  auto t0 = std::chrono::steady_clock::now();
  logging::Info("draining", {{"reason", reason},
                             {"queued", ctx_->queue.size()},
                             {"inflight_solves", ctx_->scheduler.inflight()},
                             {"drain_timeout_s", config_.drain_timeout_s}});
  auto drain_until =
      t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
               std::chrono::duration<double>(config_.drain_timeout_s));
  bool drained = ctx_->scheduler.WaitIdle(drain_until);
  if (!drained) {
    logging::Warn("drain timeout: cancelling the remaining jobs",
                  {{"queued", ctx_->queue.size()},
                   {"inflight_solves", ctx_->scheduler.inflight()}});
    ctx_->scheduler.CancelAll("cancelled: the daemon shut down");
    // Running solves poll the cancel flag every iteration.
    ctx_->scheduler.WaitIdle(std::chrono::steady_clock::now() +
                             std::chrono::seconds(30));
  }
  ctx_->scheduler.Stop();
  housekeeping_stop_.store(true);
  if (housekeeping_thread_.joinable()) housekeeping_thread_.join();
  server_->stop();
  if (http_thread_.joinable()) http_thread_.join();
  if (config_.warm_start_enabled && config_.warm_start_snapshot) {
    std::string err =
        ctx_->cache.SaveSnapshot(config_.warm_start_snapshot_path);
    if (!err.empty()) {
      logging::Error("warm-start snapshot failed", {{"error", err}});
    } else {
      logging::Info("warm-start snapshot saved",
                    {{"path", config_.warm_start_snapshot_path},
                     {"entries", ctx_->cache.size()}});
    }
  }
  logging::Info("stopped",
                {{"drained", drained},
                 {"duration_ms", std::chrono::duration<double, std::milli>(
                                     std::chrono::steady_clock::now() - t0)
                                     .count()}});
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopped_ = true;
  }
  cv_.notify_all();
}

void Daemon::Wait() {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [&] { return !started_ || stopped_; });
}

}  // namespace vertiplan::service
