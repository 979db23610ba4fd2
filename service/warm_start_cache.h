#pragma once

#include <chrono>
#include <cstddef>
#include <list>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

#include <nlohmann/json.hpp>

namespace vertiplan::service {

class Metrics;

// What makes a cached trajectory a fitting initial guess.
struct WarmStartKey {
  std::string site;
  std::string vehicle;
  std::string mission;
  std::string mesh;  // mesh signature (MeshSignature)

  std::string ToString() const;
};

// The mesh signature of a request: the solver method and every mission or
// solver field that shapes the discretisation (keys named nodes, mesh,
// segments or phases' node counts). Requests that differ only in boundary
// values, times or weights share it, so a cached solution can seed them.
std::string MeshSignature(const nlohmann::json& request);

// Converged trajectories per site: a bounded LRU per site with a TTL.
// Thread-safe.
class WarmStartCache {
 public:
  struct Entry {
    std::string id;  // stable name of the entry, reported in results
    WarmStartKey key;
    nlohmann::json trajectory;
    std::string source_request_id;
    std::chrono::system_clock::time_point stored_at;
    std::uint64_t hits = 0;
  };

  // metrics may be null.
  WarmStartCache(std::size_t capacity_per_site, double ttl_s, Metrics* metrics);

  // Counts a hit or a miss; expired entries are misses (and removed).
  std::optional<Entry> Lookup(const WarmStartKey& key);
  void Store(const WarmStartKey& key, nlohmann::json trajectory,
             const std::string& source_request_id);
  std::size_t PurgeExpired();
  std::size_t size() const;

  // JSON file with every live entry; "" or an error.
  std::string SaveSnapshot(const std::string& path) const;
  // Adds the entries of a snapshot that are still within the TTL; "" or an
  // error. A missing file is not an error (first start).
  std::string LoadSnapshot(const std::string& path, std::size_t* loaded);

 private:
  using Clock = std::chrono::system_clock;  // wall: snapshots outlive runs
  struct Site {
    std::list<Entry> lru;  // front = most recent
    std::unordered_map<std::string, std::list<Entry>::iterator> index;
  };
  bool Expired(const Entry& e, Clock::time_point now) const;
  void InsertLocked(Entry e);
  void UpdateGaugeLocked();

  const std::size_t capacity_;
  const Clock::duration ttl_;
  Metrics* metrics_;
  mutable std::mutex mu_;
  std::map<std::string, Site> sites_;
  std::size_t count_ = 0;
};

}  // namespace vertiplan::service
