#include "service/metrics.h"

#include <prometheus/text_serializer.h>

#include "service/build_info.h"

namespace vertiplan::service {
namespace {

// Seconds, tuned to solves of milliseconds to a minute; one set per family.
const prometheus::Histogram::BucketBoundaries& TimeBuckets() {
  static const prometheus::Histogram::BucketBoundaries b = {
      0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25,
      0.5,   1,      2.5,   5,    10,    30,   60};
  return b;
}

const prometheus::Histogram::BucketBoundaries& IterationBuckets() {
  static const prometheus::Histogram::BucketBoundaries b = {
      1, 2, 3, 5, 8, 10, 15, 20, 30, 50, 100, 200, 500, 1000};
  return b;
}

}  // namespace

Metrics::Metrics() : registry_(std::make_shared<prometheus::Registry>()) {
  using prometheus::BuildCounter;
  using prometheus::BuildGauge;
  using prometheus::BuildHistogram;
  auto& reg = *registry_;
  requests_ = &BuildCounter()
                   .Name("vertiplan_requests_total")
                   .Help("Planning requests by transport and outcome")
                   .Register(reg);
  rejected_ = &BuildCounter()
                   .Name("vertiplan_rejected_total")
                   .Help("Requests refused at admission or expired, by reason")
                   .Register(reg);
  queue_depth_ = &BuildGauge()
                      .Name("vertiplan_queue_depth")
                      .Help("Jobs waiting for a worker")
                      .Register(reg)
                      .Add({});
  inflight_ = &BuildGauge()
                   .Name("vertiplan_inflight_solves")
                   .Help("Solves running on workers")
                   .Register(reg)
                   .Add({});
  queue_wait_ = &BuildHistogram()
                     .Name("vertiplan_queue_wait_seconds")
                     .Help("Time from admission to a worker picking the job")
                     .Register(reg)
                     .Add({}, TimeBuckets());
  request_duration_ = &BuildHistogram()
                           .Name("vertiplan_request_duration_seconds")
                           .Help("Time from admission to a terminal state")
                           .Register(reg)
                           .Add({}, TimeBuckets());
  solve_duration_ = &BuildHistogram()
                         .Name("vertiplan_solve_duration_seconds")
                         .Help("Wall time of a solve on a worker, by mission")
                         .Register(reg);
  iterations_ = &BuildHistogram()
                     .Name("vertiplan_solver_iterations")
                     .Help("Solver outer iterations per solve, by mission")
                     .Register(reg);
  cache_hits_ = &BuildCounter()
                     .Name("vertiplan_warmstart_cache_hits_total")
                     .Help("Warm-start cache lookups that found an entry")
                     .Register(reg)
                     .Add({});
  cache_misses_ = &BuildCounter()
                       .Name("vertiplan_warmstart_cache_misses_total")
                       .Help("Warm-start cache lookups that found none")
                       .Register(reg)
                       .Add({});
  cache_entries_ = &BuildGauge()
                        .Name("vertiplan_warmstart_cache_entries")
                        .Help("Entries in the warm-start cache")
                        .Register(reg)
                        .Add({});
  // Every known series exists from the start at 0, so rate() and alerts
  // see them before the first event.
  for (const char* reason :
       {"queue_full", "draining", "too_large", "deadline", "malformed",
        "invalid", "infeasible", "conflict"}) {
    rejected_->Add({{"reason", reason}});
  }
  for (const char* outcome :
       {"accepted", "duplicate", "invalid", "rejected", "conflict", "succeeded",
        "failed", "cancelled", "expired"}) {
    requests_->Add({{"transport", "http"}, {"outcome", outcome}});
  }
  BuildGauge()
      .Name("vertiplan_build_info")
      .Help("Build facts as labels; always 1")
      .Register(reg)
      .Add({{"version", build_info::kVersion},
            {"git_commit", build_info::kGitCommit},
            {"build_type", build_info::kBuildType}})
      .Set(1);
}

void Metrics::CountRequest(const std::string& transport,
                           const std::string& outcome) {
  requests_->Add({{"transport", transport}, {"outcome", outcome}}).Increment();
}

void Metrics::CountRejected(const std::string& reason) {
  rejected_->Add({{"reason", reason}}).Increment();
}

void Metrics::ObserveQueueWait(double seconds) {
  queue_wait_->Observe(seconds);
}

void Metrics::ObserveRequestDuration(double seconds) {
  request_duration_->Observe(seconds);
}

void Metrics::ObserveSolve(const std::string& mission, double seconds,
                           int iterations) {
  solve_duration_->Add({{"mission", mission}}, TimeBuckets()).Observe(seconds);
  if (iterations >= 0) {
    iterations_->Add({{"mission", mission}}, IterationBuckets())
        .Observe(iterations);
  }
}

std::string Metrics::Serialize() const {
  prometheus::TextSerializer s;
  return s.Serialize(registry_->Collect());
}

}  // namespace vertiplan::service
