#include "service/dds/dds_bridge.h"

#include <unistd.h>

#include <chrono>

#include "api/rfc3339.h"
#include "service/admission.h"
#include "service/logging.h"

namespace vertiplan::service {

DdsBridge::DdsBridge(ServiceContext* ctx) : ctx_(ctx) {}

DdsBridge::~DdsBridge() { Stop(); }

std::string DdsBridge::Start(const ServiceConfig& config,
                             const std::string& version) {
  dds::DdsOptions o;
  o.instance_id = config.dds_instance_id.empty()
                      ? "vertiplan-" + std::to_string(getpid())
                      : config.dds_instance_id;
  o.version = version;
  o.sites = config.DdsSites();
  o.workers = config.EffectiveWorkers();
  std::string error;
  transport_ = dds::DdsTransport::Create(o, this, &error);
  if (!transport_) return "dds: " + error;
  transport_->Start();
  heartbeat_ = std::thread([this] { Heartbeat(); });
  logging::Info(
      "dds transport started",
      {{"instance_id", o.instance_id},
       {"sites", o.sites.empty() ? std::string("*") : config.dds_sites}});
  return "";
}

void DdsBridge::StopIntake() {
  if (transport_) transport_->StopIntake();
}

void DdsBridge::Stop() {
  stop_ = true;
  if (heartbeat_.joinable()) heartbeat_.join();
  if (transport_) {
    transport_->Stop();
    logging::Info(
        "dds transport stopped",
        {{"requests_taken", transport_->requests_taken()},
         {"requests_left_while_draining", transport_->requests_dropped()}});
  }
}

std::optional<nlohmann::json> DdsBridge::Submit(const dds::DdsRequest& r) {
  // The DDS envelope may carry priority and deadline outside the body; the
  // body's own fields win.
  std::string body = r.body_json;
  auto parsed = nlohmann::json::parse(body, nullptr, false);
  if (parsed.is_object()) {
    bool changed = false;
    if (r.deadline_ns > 0 && !parsed.contains("deadline") &&
        !parsed.contains("timeout_ms")) {
      parsed["deadline"] =
          api::FormatRfc3339Utc(std::chrono::system_clock::time_point(
              std::chrono::duration_cast<std::chrono::system_clock::duration>(
                  std::chrono::nanoseconds(r.deadline_ns))));
      changed = true;
    }
    if (r.priority != 0 && !parsed.contains("priority")) {
      parsed["priority"] = r.priority;
      changed = true;
    }
    if (changed) body = parsed.dump();
  }
  Admission a = Admit(*ctx_, body, r.request_id, "dds");
  if (!a.job) {
    nlohmann::json problem =
        a.problem.is_object() ? a.problem : nlohmann::json::object();
    if (!problem.contains("request_id")) problem["request_id"] = a.request_id;
    return problem;
  }
  std::shared_ptr<Job> job = a.job;
  const std::string site = r.site_id.empty() ? job->site : r.site_id;
  {
    std::lock_guard<std::mutex> lock(mu_);
    waiting_[job->id] = {job, site};
  }
  transport_->PublishStatus(
      job->id, site, std::string(JobStateName(job->CurrentState())), 0, 0.0);
  // The job may have finished before it was recorded (a known result, or a
  // very fast solve); whoever removes it from waiting_ answers it.
  if (IsTerminal(job->CurrentState())) {
    std::lock_guard<std::mutex> lock(mu_);
    if (waiting_.erase(job->id) > 0) return ResponseOf(*job);
  }
  return std::nullopt;
}

void DdsBridge::OnJobFinished(const std::shared_ptr<Job>& job) {
  std::string site;
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = waiting_.find(job->id);
    if (it == waiting_.end()) return;
    site = it->second.second;
    waiting_.erase(it);
  }
  if (transport_) {
    transport_->PublishStatus(job->id, site,
                              std::string(JobStateName(job->CurrentState())),
                              job->iteration.load(), job->objective.load());
    transport_->PublishResult(job->id, site, ResponseOf(*job));
  }
}

nlohmann::json DdsBridge::ResponseOf(const Job& job) {
  std::lock_guard<std::mutex> lock(job.mu);
  if (job.result.is_object()) return job.result;
  // Cancelled or expired before a solve ran.
  std::string state(JobStateName(job.state));
  return {{"request_id", job.id},
          {"status", state},
          {"message", job.error.empty() ? state : job.error}};
}

void DdsBridge::Heartbeat() {
  int tick = 0;
  while (!stop_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (++tick % 5 != 0) continue;
    transport_->SetServiceState(static_cast<int>(ctx_->queue.size()),
                                ctx_->Ready());
    ctx_->metrics.dds_matched_request_writers().Set(
        transport_->matched_request_writers());
    ctx_->metrics.dds_matched_result_readers().Set(
        transport_->matched_result_readers());
    std::vector<std::pair<std::shared_ptr<Job>, std::string>> running;
    {
      std::lock_guard<std::mutex> lock(mu_);
      for (const auto& [id, entry] : waiting_) {
        if (entry.first->CurrentState() == JobState::kRunning) {
          running.push_back(entry);
        }
      }
    }
    for (const auto& [job, site] : running) {
      transport_->PublishStatus(job->id, site, "running", job->iteration.load(),
                                job->objective.load());
    }
  }
}

}  // namespace vertiplan::service
