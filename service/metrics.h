#pragma once

#include <memory>
#include <string>

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

namespace vertiplan::service {

// The daemon's Prometheus series (names in docs/service.md), served as text
// at GET /metrics by our own HTTP server. Thread-safe.
class Metrics {
 public:
  Metrics();

  // outcome: accepted | duplicate | invalid | rejected | conflict |
  // succeeded | failed | cancelled | expired
  void CountRequest(const std::string& transport, const std::string& outcome);
  // reason: queue_full | draining | too_large | deadline | malformed |
  // invalid | infeasible | conflict
  void CountRejected(const std::string& reason);
  void ObserveQueueWait(double seconds);
  void ObserveSolve(const std::string& mission, double seconds, int iterations);
  void ObserveRequestDuration(double seconds);

  prometheus::Gauge& queue_depth() { return *queue_depth_; }
  prometheus::Gauge& inflight_solves() { return *inflight_; }
  prometheus::Counter& cache_hits() { return *cache_hits_; }
  prometheus::Counter& cache_misses() { return *cache_misses_; }
  prometheus::Gauge& cache_entries() { return *cache_entries_; }

  // Prometheus text exposition format 0.0.4.
  std::string Serialize() const;
  static constexpr const char* kContentType =
      "text/plain; version=0.0.4; charset=utf-8";

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>* requests_;
  prometheus::Family<prometheus::Counter>* rejected_;
  prometheus::Family<prometheus::Histogram>* solve_duration_;
  prometheus::Family<prometheus::Histogram>* iterations_;
  prometheus::Histogram* queue_wait_;
  prometheus::Histogram* request_duration_;
  prometheus::Gauge* queue_depth_;
  prometheus::Gauge* inflight_;
  prometheus::Counter* cache_hits_;
  prometheus::Counter* cache_misses_;
  prometheus::Gauge* cache_entries_;
};

}  // namespace vertiplan::service
