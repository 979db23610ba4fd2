#include "service/scheduler.h"

#include <algorithm>

#include "service/logging.h"
#include "service/metrics.h"
#include "service/warm_start_cache.h"

namespace vertiplan::service {
namespace {

double Since(SteadyTime t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t)
      .count();
}

std::string ResultStatus(const nlohmann::json& result) {
  if (result.is_object() && result.contains("status") &&
      result["status"].is_string()) {
    return result["status"].get<std::string>();
  }
  return "internal";
}

int ResultIterations(const nlohmann::json& result, int fallback) {
  if (!result.is_object() || !result.contains("report")) return fallback;
  const auto& r = result["report"];
  if (!r.is_object() || !r.contains("iterations")) return fallback;
  const auto& it = r["iterations"];
  if (it.is_number_integer()) return it.get<int>();
  if (it.is_array()) return static_cast<int>(it.size());
  return fallback;
}

WarmStartKey KeyFor(const Job& job) {
  return {job.site, job.vehicle, job.mission, MeshSignature(job.request)};
}

}  // namespace

JobState StateForResultStatus(const std::string& status) {
  if (status == "ok" || status == "not_converged" || status == "deadline") {
    return JobState::kSucceeded;
  }
  if (status == "cancelled") return JobState::kCancelled;
  return JobState::kFailed;
}

Scheduler::Scheduler(SchedulerOptions options,
                     std::shared_ptr<const Pipeline> pipeline, JobQueue* queue,
                     Metrics* metrics, WarmStartCache* cache)
    : options_(options),
      pipeline_(std::move(pipeline)),
      queue_(queue),
      metrics_(metrics),
      cache_(cache) {}

Scheduler::~Scheduler() { Stop(); }

void Scheduler::Start() {
  if (started_.exchange(true)) return;
  for (int i = 0; i < std::max(1, options_.workers); ++i) {
    threads_.emplace_back([this] { WorkerLoop(); });
  }
}

void Scheduler::Stop() {
  if (!started_.load() || stopped_.exchange(true)) return;
  queue_->Close();
  for (auto& t : threads_) t.join();
  threads_.clear();
}

void Scheduler::UpdateQueueGauge() {
  if (metrics_) {
    metrics_->queue_depth().Set(static_cast<double>(queue_->size()));
  }
}

void Scheduler::WorkerLoop() {
  for (;;) {
    std::shared_ptr<Job> job = queue_->Pop();
    if (!job) return;
    UpdateQueueGauge();
    RunJob(job);
    queue_->Done();
    idle_cv_.notify_all();
  }
}

void Scheduler::RunJob(const std::shared_ptr<Job>& job) {
  auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard<std::mutex> lock(job->mu);
    if (IsTerminal(job->state)) return;
    if (job->cancel_requested.load()) {
      // Cancelled between Pop and here: never start it.
    } else if (job->deadline && *job->deadline <= now) {
      // Expired while queued.
    } else {
      job->state = JobState::kRunning;
      job->started = now;
    }
  }
  if (job->cancel_requested.load() &&
      job->CurrentState() != JobState::kRunning) {
    Finish(job, JobState::kCancelled, nullptr, "cancelled before it started");
    return;
  }
  if (job->CurrentState() != JobState::kRunning) {
    if (metrics_) metrics_->CountRejected("deadline");
    Finish(job, JobState::kExpired, nullptr,
           "deadline passed while queued; not solved");
    return;
  }
  if (metrics_) metrics_->ObserveQueueWait(Since(job->created));

  std::optional<WarmStartCache::Entry> warm;
  if (options_.warm_start && cache_ != nullptr)
    warm = cache_->Lookup(KeyFor(*job));

  api::SolveControl control;
  Job* raw = job.get();
  control.should_cancel = [raw] { return raw->cancel_requested.load(); };
  auto budget = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(options_.max_solve_s));
  control.deadline = now + budget;
  if (job->deadline && *job->deadline < *control.deadline) {
    control.deadline = job->deadline;
  }
  control.on_progress = [raw](const api::Progress& p) {
    raw->iteration.store(p.iteration);
    raw->objective.store(p.objective);
  };
  if (warm) control.warm_start = &warm->trajectory;

  {
    std::lock_guard<std::mutex> lock(running_mu_);
    running_.push_back(job);
  }
  inflight_.fetch_add(1);
  if (metrics_) metrics_->inflight_solves().Increment();
  logging::Info("solve started", {{"request_id", job->id},
                                  {"site", job->site},
                                  {"mission", job->mission},
                                  {"warm_start", warm.has_value()}});
  auto t0 = std::chrono::steady_clock::now();
  nlohmann::json result;
  try {
    result = pipeline_->Run(job->request, control);
  } catch (const std::exception& e) {
    result = {{"request_id", job->id},
              {"status", "internal"},
              {"message", std::string("pipeline threw: ") + e.what()}};
  } catch (...) {
    result = {{"request_id", job->id},
              {"status", "internal"},
              {"message", "pipeline threw"}};
  }
  double solve_s = Since(t0);
  inflight_.fetch_sub(1);
  if (metrics_) metrics_->inflight_solves().Decrement();
  {
    std::lock_guard<std::mutex> lock(running_mu_);
    running_.erase(std::remove(running_.begin(), running_.end(), job),
                   running_.end());
  }

  std::string status = ResultStatus(result);
  nlohmann::json ws = {{"used", warm.has_value()}};
  if (warm) {
    ws["entry"] = warm->id;
    ws["source_request_id"] = warm->source_request_id;
    ws["stored_at"] = FormatUtc(warm->stored_at);
  }
  if (result.is_object()) {
    if (!result.contains("warm_start") || result["warm_start"].is_null()) {
      result["warm_start"] = ws;
    } else if (result["warm_start"].is_object()) {
      for (const auto& [k, v] : ws.items()) {
        if (!result["warm_start"].contains(k)) result["warm_start"][k] = v;
      }
    }
  }
  {
    std::lock_guard<std::mutex> lock(job->mu);
    job->warm_start = ws;
  }
  int iterations = ResultIterations(result, job->iteration.load());
  if (metrics_) metrics_->ObserveSolve(job->mission, solve_s, iterations);
  // Only converged plans seed later solves.
  if (status == "ok" && options_.warm_start && cache_ != nullptr &&
      result.is_object() && result.contains("trajectory") &&
      !result["trajectory"].empty()) {
    cache_->Store(KeyFor(*job), result["trajectory"], job->id);
  }
  JobState state = StateForResultStatus(status);
  std::string error;
  if (state != JobState::kSucceeded && result.is_object()) {
    error = result.value("message", status);
  }
  if (state == JobState::kCancelled && error.empty()) error = "cancelled";
  Finish(job, state, std::move(result), error);
  logging::Info("solve finished", {{"request_id", job->id},
                                   {"site", job->site},
                                   {"mission", job->mission},
                                   {"status", status},
                                   {"outcome", JobStateName(state)},
                                   {"iterations", iterations},
                                   {"duration_ms", solve_s * 1e3}});
}

bool Scheduler::Finish(const std::shared_ptr<Job>& job, JobState state,
                       nlohmann::json result, const std::string& error) {
  double total_s = 0;
  {
    std::lock_guard<std::mutex> lock(job->mu);
    if (IsTerminal(job->state)) return false;
    job->state = state;
    job->finished = std::chrono::steady_clock::now();
    job->finished_wall = std::chrono::system_clock::now();
    if (!result.is_null()) job->result = std::move(result);
    job->error = error;
    total_s =
        std::chrono::duration<double>(*job->finished - job->created).count();
  }
  // Metrics first: a waiter woken below may read them at once.
  if (metrics_) {
    metrics_->CountRequest(job->transport, std::string(JobStateName(state)));
    metrics_->ObserveRequestDuration(total_s);
  }
  job->cv.notify_all();
  idle_cv_.notify_all();
  if (finish_observer_) finish_observer_(job);
  return true;
}

bool Scheduler::Cancel(const std::shared_ptr<Job>& job,
                       const std::string& why) {
  JobState s = job->CurrentState();
  if (IsTerminal(s)) return false;
  job->cancel_requested.store(true);
  if (queue_->Remove(job.get())) {
    UpdateQueueGauge();
    Finish(job, JobState::kCancelled, nullptr, why);
  }
  // A running job (or one a worker just took) stops at its next poll.
  return true;
}

int Scheduler::ExpireQueued() {
  auto expired = queue_->TakeExpired(std::chrono::steady_clock::now());
  if (!expired.empty()) UpdateQueueGauge();
  int n = 0;
  for (const auto& job : expired) {
    if (Finish(job, JobState::kExpired, nullptr,
               "deadline passed while queued; not solved")) {
      ++n;
      if (metrics_) metrics_->CountRejected("deadline");
      logging::Info("job expired in queue", {{"request_id", job->id},
                                             {"site", job->site},
                                             {"mission", job->mission},
                                             {"outcome", "expired"}});
    }
  }
  return n;
}

bool Scheduler::WaitIdle(SteadyTime until) {
  std::unique_lock<std::mutex> lock(running_mu_);
  for (;;) {
    if (queue_->Idle()) {
      return true;
    }
    if (std::chrono::steady_clock::now() >= until) return false;
    // Short waits: the queue has its own lock, so poll as well as wait.
    idle_cv_.wait_for(lock, std::chrono::milliseconds(20));
  }
}

void Scheduler::CancelAll(const std::string& why) {
  for (const auto& job : queue_->TakeAll()) {
    job->cancel_requested.store(true);
    Finish(job, JobState::kCancelled, nullptr, why);
  }
  UpdateQueueGauge();
  std::lock_guard<std::mutex> lock(running_mu_);
  for (const auto& job : running_) job->cancel_requested.store(true);
}

}  // namespace vertiplan::service
