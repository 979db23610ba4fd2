#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "service/job.h"

namespace vertiplan::service {

// Every known job by id. Finished jobs are dropped after a TTL, and the
// oldest finished ones first when the store is over its size bound.
// Thread-safe.
class JobStore {
 public:
  JobStore(double ttl_s, std::size_t max_jobs)
      : ttl_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(ttl_s))),
        max_jobs_(max_jobs) {}

  std::shared_ptr<Job> Find(const std::string& id) const;
  // Inserts unless the id exists; returns the job stored under the id.
  std::shared_ptr<Job> Insert(std::shared_ptr<Job> job);
  // Drops finished jobs older than the TTL; returns how many.
  std::size_t Purge(SteadyTime now);
  // Newest first, optionally filtered; at most `limit`.
  std::vector<std::shared_ptr<Job>> List(const std::optional<std::string>& site,
                                         const std::optional<JobState>& state,
                                         std::size_t limit) const;
  std::vector<std::shared_ptr<Job>> All() const;
  std::size_t size() const;

 private:
  void EvictOverflowLocked();

  const std::chrono::steady_clock::duration ttl_;
  const std::size_t max_jobs_;
  mutable std::mutex mu_;
  std::unordered_map<std::string, std::shared_ptr<Job>> jobs_;
};

}  // namespace vertiplan::service
