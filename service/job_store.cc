#include "service/job_store.h"

#include <algorithm>

namespace vertiplan::service {

std::shared_ptr<Job> JobStore::Find(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

std::shared_ptr<Job> JobStore::Insert(std::shared_ptr<Job> job) {
  std::lock_guard<std::mutex> lock(mu_);
  auto [it, inserted] = jobs_.emplace(job->id, job);
  if (inserted) EvictOverflowLocked();
  return it->second;
}

void JobStore::EvictOverflowLocked() {
  if (jobs_.size() <= max_jobs_) return;
  // Oldest finished first; live jobs are never evicted (the queue bounds them).
  std::vector<std::pair<SteadyTime, std::string>> finished;
  for (const auto& [id, job] : jobs_) {
    std::lock_guard<std::mutex> jl(job->mu);
    if (job->finished) finished.emplace_back(*job->finished, id);
  }
  std::sort(finished.begin(), finished.end());
  for (const auto& f : finished) {
    if (jobs_.size() <= max_jobs_) break;
    jobs_.erase(f.second);
  }
}

std::size_t JobStore::Purge(SteadyTime now) {
  std::lock_guard<std::mutex> lock(mu_);
  std::size_t n = 0;
  for (auto it = jobs_.begin(); it != jobs_.end();) {
    bool old = false;
    {
      std::lock_guard<std::mutex> jl(it->second->mu);
      old = it->second->finished && now - *it->second->finished > ttl_;
    }
    if (old) {
      it = jobs_.erase(it);
      ++n;
    } else {
      ++it;
    }
  }
  return n;
}

std::vector<std::shared_ptr<Job>> JobStore::List(
    const std::optional<std::string>& site,
    const std::optional<JobState>& state, std::size_t limit) const {
  std::vector<std::shared_ptr<Job>> out;
  for (auto& job : All()) {
    if (site && job->site != *site) continue;
    if (state && job->CurrentState() != *state) continue;
    out.push_back(job);
  }
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return a->seq > b->seq; });
  if (out.size() > limit) out.resize(limit);
  return out;
}

std::vector<std::shared_ptr<Job>> JobStore::All() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<std::shared_ptr<Job>> out;
  out.reserve(jobs_.size());
  for (const auto& [id, job] : jobs_) out.push_back(job);
  return out;
}

std::size_t JobStore::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  return jobs_.size();
}

}  // namespace vertiplan::service
