#include "service/job_queue.h"

namespace vertiplan::service {

bool JobQueue::TryPush(std::shared_ptr<Job> job) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (closed_ || entries_.size() >= capacity_) return false;
    Entry e{job->priority, job->deadline.value_or(SteadyTime::max()), job->seq,
            job};
    entries_.insert(std::move(e));
  }
  cv_.notify_one();
  return true;
}

std::shared_ptr<Job> JobQueue::Pop() {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [&] { return closed_ || !entries_.empty(); });
  if (closed_) return nullptr;
  auto it = entries_.begin();
  auto job = it->job;
  entries_.erase(it);
  ++in_hand_;
  return job;
}

void JobQueue::Done() {
  std::lock_guard<std::mutex> lock(mu_);
  if (in_hand_ > 0) --in_hand_;
}

bool JobQueue::Idle() const {
  std::lock_guard<std::mutex> lock(mu_);
  return entries_.empty() && in_hand_ == 0;
}

bool JobQueue::Remove(const Job* job) {
  std::lock_guard<std::mutex> lock(mu_);
  for (auto it = entries_.begin(); it != entries_.end(); ++it) {
    if (it->job.get() == job) {
      entries_.erase(it);
      return true;
    }
  }
  return false;
}

std::vector<std::shared_ptr<Job>> JobQueue::TakeExpired(SteadyTime now) {
  std::vector<std::shared_ptr<Job>> out;
  std::lock_guard<std::mutex> lock(mu_);
  for (auto it = entries_.begin(); it != entries_.end();) {
    if (it->deadline < now) {
      out.push_back(it->job);
      it = entries_.erase(it);
    } else {
      ++it;
    }
  }
  return out;
}

std::vector<std::shared_ptr<Job>> JobQueue::TakeAll() {
  std::vector<std::shared_ptr<Job>> out;
  std::lock_guard<std::mutex> lock(mu_);
  for (const auto& e : entries_) out.push_back(e.job);
  entries_.clear();
  return out;
}

void JobQueue::Close() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    closed_ = true;
  }
  cv_.notify_all();
}

std::size_t JobQueue::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  return entries_.size();
}

}  // namespace vertiplan::service
