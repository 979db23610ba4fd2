#pragma once

#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <set>
#include <vector>

#include "service/job.h"

namespace vertiplan::service {

// Bounded queue of jobs waiting for a worker: highest priority first, then
// earliest deadline (none = last), then arrival order. Thread-safe.
class JobQueue {
 public:
  explicit JobQueue(std::size_t capacity) : capacity_(capacity) {}

  // False when full or closed; the job is then not queued.
  bool TryPush(std::shared_ptr<Job> job);
  // Blocks for the next job; nullptr once Close() was called. Each job
  // returned counts as in hand until Done().
  std::shared_ptr<Job> Pop();
  void Done();
  // Nothing queued and nothing in hand.
  bool Idle() const;
  // Removes a queued job (cancellation); false when no longer queued.
  bool Remove(const Job* job);
  // Removes and returns the jobs whose deadline is before `now`.
  std::vector<std::shared_ptr<Job>> TakeExpired(SteadyTime now);
  // Removes and returns every queued job.
  std::vector<std::shared_ptr<Job>> TakeAll();
  // Wakes every Pop() with nullptr; later pushes fail.
  void Close();

  std::size_t size() const;
  std::size_t capacity() const { return capacity_; }

 private:
  struct Entry {
    int priority;
    SteadyTime deadline;
    std::uint64_t seq;
    std::shared_ptr<Job> job;
  };
  struct Order {
    bool operator()(const Entry& a, const Entry& b) const {
      if (a.priority != b.priority) return a.priority > b.priority;
      if (a.deadline != b.deadline) return a.deadline < b.deadline;
      return a.seq < b.seq;
    }
  };

  const std::size_t capacity_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::set<Entry, Order> entries_;
  bool closed_ = false;
  std::size_t in_hand_ = 0;
};

}  // namespace vertiplan::service
