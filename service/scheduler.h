#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "service/job.h"
#include "service/job_queue.h"
#include "service/pipeline.h"

namespace vertiplan::service {

class Metrics;
class WarmStartCache;

struct SchedulerOptions {
  int workers = 1;
  double max_solve_s = 120.0;  // solve budget without a request deadline
  bool warm_start = true;
};

// The worker pool: takes jobs from the queue, runs them through the
// pipeline with a SolveControl (cancel flag, deadline, progress), records
// the outcome on the job, the metrics and the warm-start cache.
class Scheduler {
 public:
  // metrics and cache may be null.
  Scheduler(SchedulerOptions options, std::shared_ptr<const Pipeline> pipeline,
            JobQueue* queue, Metrics* metrics, WarmStartCache* cache);
  ~Scheduler();

  void Start();
  // Closes the queue and joins the workers (running solves finish first).
  void Stop();
  bool running() const { return started_.load() && !stopped_.load(); }

  // Cancels a job: a queued one at once, a running one at its next
  // iteration. False when the job was already terminal.
  bool Cancel(const std::shared_ptr<Job>& job, const std::string& why);
  // Marks queued jobs past their deadline expired; returns how many.
  int ExpireQueued();
  // Blocks until nothing is queued or running, or until `until`.
  bool WaitIdle(SteadyTime until);
  // Cancels every queued and running job.
  void CancelAll(const std::string& why);
  int inflight() const { return inflight_.load(); }

  // Moves a job to a terminal state exactly once (false if it already was),
  // updating metrics and waking waiters.
  bool Finish(const std::shared_ptr<Job>& job, JobState state,
              nlohmann::json result, const std::string& error);

 private:
  void WorkerLoop();
  void RunJob(const std::shared_ptr<Job>& job);
  void UpdateQueueGauge();

  SchedulerOptions options_;
  std::shared_ptr<const Pipeline> pipeline_;
  JobQueue* queue_;
  Metrics* metrics_;
  WarmStartCache* cache_;
  std::vector<std::thread> threads_;
  std::atomic<bool> started_{false};
  std::atomic<bool> stopped_{false};
  std::atomic<int> inflight_{0};

  std::mutex running_mu_;
  std::vector<std::shared_ptr<Job>> running_;
  std::condition_variable idle_cv_;
};

// Maps a v1 response "status" to the job's terminal state: a plan came back
// (ok, not_converged, deadline) -> succeeded; cancelled -> cancelled; else
// failed.
JobState StateForResultStatus(const std::string& status);

}  // namespace vertiplan::service
