#include "service/warm_start_cache.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string_view>

#include "service/metrics.h"

namespace vertiplan::service {
namespace {

bool ShapesMesh(const std::string& key) {
  for (const char* k : {"nodes", "mesh", "segments", "num_nodes", "n_nodes",
                        "intervals", "phases_nodes"}) {
    if (key == k) return true;
  }
  for (std::string_view suffix : {"_nodes", "_segments", "_intervals"}) {
    if (key.size() > suffix.size() &&
        key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0) {
      return true;
    }
  }
  return false;
}

// Collects mesh-shaping fields at any depth, in key order (json objects are
// sorted), so the signature is canonical.
void Collect(const nlohmann::json& j, const std::string& path,
             nlohmann::json* out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      if (ShapesMesh(k)) {
        (*out)[path + "/" + k] = v;
      } else if (v.is_structured()) {
        Collect(v, path + "/" + k, out);
      }
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (j[i].is_structured())
        Collect(j[i], path + "/" + std::to_string(i), out);
    }
  }
}

}  // namespace

std::string WarmStartKey::ToString() const {
  return site + "|" + vehicle + "|" + mission + "|" + mesh;
}

std::string MeshSignature(const nlohmann::json& request) {
  nlohmann::json sig = nlohmann::json::object();
  std::string method = "auto";
  if (request.contains("solver") && request["solver"].is_object()) {
    const auto& s = request["solver"];
    if (s.contains("method") && s["method"].is_string()) {
      method = s["method"].get<std::string>();
    }
    Collect(s, "/solver", &sig);
  }
  if (request.contains("mission"))
    Collect(request["mission"], "/mission", &sig);
  return method + (sig.empty() ? "" : ":" + sig.dump());
}

WarmStartCache::WarmStartCache(std::size_t capacity_per_site, double ttl_s,
                               Metrics* metrics)
    : capacity_(capacity_per_site),
      ttl_(std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(ttl_s))),
      metrics_(metrics) {}

bool WarmStartCache::Expired(const Entry& e, Clock::time_point now) const {
  return now - e.stored_at > ttl_;
}

std::optional<WarmStartCache::Entry> WarmStartCache::Lookup(
    const WarmStartKey& key) {
  std::lock_guard<std::mutex> lock(mu_);
  auto now = Clock::now();
  auto sit = sites_.find(key.site);
  if (sit != sites_.end()) {
    Site& site = sit->second;
    auto it = site.index.find(key.ToString());
    if (it != site.index.end()) {
      if (!Expired(*it->second, now)) {
        site.lru.splice(site.lru.begin(), site.lru, it->second);
        ++it->second->hits;
        if (metrics_) metrics_->cache_hits().Increment();
        return *it->second;
      }
      site.lru.erase(it->second);
      site.index.erase(it);
      --count_;
      UpdateGaugeLocked();
    }
  }
  if (metrics_) metrics_->cache_misses().Increment();
  return std::nullopt;
}

void WarmStartCache::Store(const WarmStartKey& key, nlohmann::json trajectory,
                           const std::string& source_request_id) {
  Entry e;
  e.key = key;
  e.trajectory = std::move(trajectory);
  e.source_request_id = source_request_id;
  e.stored_at = Clock::now();
  std::lock_guard<std::mutex> lock(mu_);
  InsertLocked(std::move(e));
}

void WarmStartCache::InsertLocked(Entry e) {
  Site& site = sites_[e.key.site];
  std::string k = e.key.ToString();
  auto it = site.index.find(k);
  if (it != site.index.end()) {
    site.lru.erase(it->second);
    site.index.erase(it);
    --count_;
  }
  // The id names the stored result so a response can say what seeded it.
  e.id = e.key.site + "/" + e.key.mission + "/" + e.source_request_id;
  site.lru.push_front(std::move(e));
  site.index[k] = site.lru.begin();
  ++count_;
  while (site.lru.size() > capacity_) {
    site.index.erase(site.lru.back().key.ToString());
    site.lru.pop_back();
    --count_;
  }
  UpdateGaugeLocked();
}

std::size_t WarmStartCache::PurgeExpired() {
  std::lock_guard<std::mutex> lock(mu_);
  auto now = Clock::now();
  std::size_t n = 0;
  for (auto& [name, site] : sites_) {
    for (auto it = site.lru.begin(); it != site.lru.end();) {
      if (Expired(*it, now)) {
        site.index.erase(it->key.ToString());
        it = site.lru.erase(it);
        --count_;
        ++n;
      } else {
        ++it;
      }
    }
  }
  if (n > 0) UpdateGaugeLocked();
  return n;
}

std::size_t WarmStartCache::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  return count_;
}

void WarmStartCache::UpdateGaugeLocked() {
  if (metrics_) metrics_->cache_entries().Set(static_cast<double>(count_));
}

std::string WarmStartCache::SaveSnapshot(const std::string& path) const {
  nlohmann::json entries = nlohmann::json::array();
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto now = Clock::now();
    for (const auto& [name, site] : sites_) {
      // Oldest first, so a reload rebuilds the same LRU order.
      for (auto it = site.lru.rbegin(); it != site.lru.rend(); ++it) {
        if (Expired(*it, now)) continue;
        entries.push_back(
            {{"site", it->key.site},
             {"vehicle", it->key.vehicle},
             {"mission", it->key.mission},
             {"mesh", it->key.mesh},
             {"source_request_id", it->source_request_id},
             {"stored_at_unix_ms",
              std::chrono::duration_cast<std::chrono::milliseconds>(
                  it->stored_at.time_since_epoch())
                  .count()},
             {"trajectory", it->trajectory}});
      }
    }
  }
  nlohmann::json doc = {{"format", "vertiplan-warmstart-v1"},
                        {"entries", entries}};
  // Write then rename, so a crash never leaves half a snapshot.
  std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return "cannot write " + tmp;
    out << doc.dump();
    if (!out) return "cannot write " + tmp;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    return "cannot rename " + tmp + " to " + path;
  }
  return "";
}

std::string WarmStartCache::LoadSnapshot(const std::string& path,
                                         std::size_t* loaded) {
  *loaded = 0;
  std::ifstream in(path);
  if (!in) return "";
  std::stringstream ss;
  ss << in.rdbuf();
  auto doc = nlohmann::json::parse(ss.str(), nullptr, false);
  if (doc.is_discarded() || !doc.is_object() ||
      doc.value("format", "") != "vertiplan-warmstart-v1" ||
      !doc.contains("entries") || !doc["entries"].is_array()) {
    return path + ": not a vertiplan warm-start snapshot";
  }
  std::lock_guard<std::mutex> lock(mu_);
  auto now = Clock::now();
  for (const auto& j : doc["entries"]) {
    if (!j.is_object() || !j.contains("trajectory")) continue;
    Entry e;
    e.key = {j.value("site", ""), j.value("vehicle", ""),
             j.value("mission", ""), j.value("mesh", "")};
    e.source_request_id = j.value("source_request_id", "");
    e.stored_at = Clock::time_point(std::chrono::duration_cast<Clock::duration>(
        std::chrono::milliseconds(j.value("stored_at_unix_ms", 0LL))));
    e.trajectory = j["trajectory"];
    if (Expired(e, now)) continue;
    InsertLocked(std::move(e));
    ++*loaded;
  }
  return "";
}

}  // namespace vertiplan::service
