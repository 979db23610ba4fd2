#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

#include "service/config.h"
#include "service/job_queue.h"
#include "service/job_store.h"
#include "service/metrics.h"
#include "service/pipeline.h"
#include "service/scheduler.h"
#include "service/warm_start_cache.h"

namespace vertiplan::service {

// Everything the transports share: one per daemon.
struct ServiceContext {
  ServiceContext(ServiceConfig cfg, std::shared_ptr<const Pipeline> p)
      : config(std::move(cfg)),
        pipeline(std::move(p)),
        queue(static_cast<std::size_t>(config.queue_capacity)),
        store(config.job_ttl_s, static_cast<std::size_t>(config.max_jobs)),
        cache(static_cast<std::size_t>(config.warm_start_capacity),
              config.warm_start_ttl_s, &metrics),
        scheduler({config.EffectiveWorkers(), config.max_solve_s,
                   config.warm_start_enabled},
                  pipeline, &queue, &metrics, &cache) {}

  // Ready: workers run and the daemon is not draining.
  bool Ready() const { return scheduler.running() && !draining.load(); }

  const ServiceConfig config;
  const std::shared_ptr<const Pipeline> pipeline;
  Metrics metrics;
  JobQueue queue;
  JobStore store;
  WarmStartCache cache;
  Scheduler scheduler;
  std::atomic<bool> draining{false};
  // Serialises the find-or-insert of request ids (idempotency).
  std::mutex admission_mu;
  std::atomic<std::uint64_t> next_seq{1};
  // Connection threads parked in a Prefer: wait.
  std::atomic<int> waiting{0};
};

}  // namespace vertiplan::service
