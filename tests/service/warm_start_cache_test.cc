#include "service/warm_start_cache.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <thread>

#include "service/metrics.h"

namespace vertiplan::service {
namespace {

WarmStartKey Key(const std::string& site, const std::string& mesh = "m") {
  return {site, "ehang184", "cruise_descent", mesh};
}

TEST(ServiceWarmStartCache, HitAfterStoreMissOtherwise) {
  Metrics metrics;
  WarmStartCache c(4, 3600, &metrics);
  EXPECT_FALSE(c.Lookup(Key("A")).has_value());
  c.Store(Key("A"), {{"x", {1, 2, 3}}}, "req-1");
  auto hit = c.Lookup(Key("A"));
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->trajectory["x"][2], 3);
  EXPECT_EQ(hit->source_request_id, "req-1");
  EXPECT_EQ(hit->id, "A/cruise_descent/req-1");
  EXPECT_FALSE(c.Lookup(Key("A", "other-mesh")).has_value());
  EXPECT_FALSE(c.Lookup(Key("B")).has_value());
  EXPECT_EQ(metrics.cache_hits().Value(), 1.0);
  EXPECT_EQ(metrics.cache_misses().Value(), 3.0);
  EXPECT_EQ(metrics.cache_entries().Value(), 1.0);
}

TEST(ServiceWarmStartCache, LruPerSite) {
  WarmStartCache c(2, 3600, nullptr);
  c.Store(Key("A", "1"), {{"v", 1}}, "r1");
  c.Store(Key("A", "2"), {{"v", 2}}, "r2");
  c.Store(Key("B", "1"), {{"v", 9}}, "rb");  // other site: own budget
  ASSERT_TRUE(c.Lookup(Key("A", "1")));      // 1 becomes most recent
  c.Store(Key("A", "3"), {{"v", 3}}, "r3");  // evicts 2
  EXPECT_TRUE(c.Lookup(Key("A", "1")));
  EXPECT_FALSE(c.Lookup(Key("A", "2")));
  EXPECT_TRUE(c.Lookup(Key("A", "3")));
  EXPECT_TRUE(c.Lookup(Key("B", "1")));
  EXPECT_EQ(c.size(), 3u);
}

TEST(ServiceWarmStartCache, StoreReplacesSameKey) {
  WarmStartCache c(2, 3600, nullptr);
  c.Store(Key("A"), {{"v", 1}}, "r1");
  c.Store(Key("A"), {{"v", 2}}, "r2");
  EXPECT_EQ(c.size(), 1u);
  EXPECT_EQ(c.Lookup(Key("A"))->trajectory["v"], 2);
}

TEST(ServiceWarmStartCache, TtlExpires) {
  WarmStartCache c(2, 0.1, nullptr);
  c.Store(Key("A"), {{"v", 1}}, "r1");
  EXPECT_TRUE(c.Lookup(Key("A")));
  EXPECT_EQ(c.PurgeExpired(), 0u);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  EXPECT_FALSE(c.Lookup(Key("A")));
  EXPECT_EQ(c.size(), 0u);
}

TEST(ServiceWarmStartCache, SnapshotRoundTrip) {
  std::string path = ::testing::TempDir() + "/ws-snapshot.json";
  std::remove(path.c_str());
  WarmStartCache a(4, 3600, nullptr);
  a.Store(Key("A", "1"), {{"v", 1}}, "r1");
  a.Store(Key("B", "2"), {{"v", 2}}, "r2");
  ASSERT_EQ(a.SaveSnapshot(path), "");
  WarmStartCache b(4, 3600, nullptr);
  std::size_t loaded = 0;
  ASSERT_EQ(b.LoadSnapshot(path, &loaded), "");
  EXPECT_EQ(loaded, 2u);
  auto hit = b.Lookup(Key("B", "2"));
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->trajectory["v"], 2);
  EXPECT_EQ(hit->source_request_id, "r2");
  // A missing file is a first start, a garbage file an error.
  WarmStartCache c(4, 3600, nullptr);
  EXPECT_EQ(c.LoadSnapshot(path + ".missing", &loaded), "");
  EXPECT_EQ(loaded, 0u);
  std::ofstream(path) << "{\"format\":\"other\"}";
  EXPECT_NE(c.LoadSnapshot(path, &loaded), "");
}

TEST(ServiceWarmStartCache, SnapshotDropsEntriesPastTtl) {
  std::string path = ::testing::TempDir() + "/ws-old.json";
  nlohmann::json doc = {{"format", "vertiplan-warmstart-v1"},
                        {"entries",
                         {{{"site", "A"},
                           {"vehicle", "ehang184"},
                           {"mission", "cruise_descent"},
                           {"mesh", "m"},
                           {"source_request_id", "old"},
                           {"stored_at_unix_ms", 1000},  // 1970
                           {"trajectory", {{"v", 1}}}}}}};
  std::ofstream(path) << doc.dump();
  WarmStartCache c(4, 3600, nullptr);
  std::size_t loaded = 7;
  ASSERT_EQ(c.LoadSnapshot(path, &loaded), "");
  EXPECT_EQ(loaded, 0u);
  EXPECT_EQ(c.size(), 0u);
}

TEST(ServiceWarmStartCache, MeshSignatureIgnoresBoundaryValues) {
  nlohmann::json a = {{"mission",
                       {{"kind", "cruise_descent"},
                        {"rta_s", 100},
                        {"phases", {{{"nodes", 20}}, {{"nodes", 10}}}}}},
                      {"solver", {{"method", "scp"}}}};
  nlohmann::json b = a;
  b["mission"]["rta_s"] = 120;  // perturbed repeat: same mesh
  nlohmann::json c = a;
  c["mission"]["phases"][1]["nodes"] = 11;  // other mesh
  nlohmann::json d = a;
  d["solver"]["method"] = "nlp";
  EXPECT_EQ(MeshSignature(a), MeshSignature(b));
  EXPECT_NE(MeshSignature(a), MeshSignature(c));
  EXPECT_NE(MeshSignature(a), MeshSignature(d));
  nlohmann::json e = {
      {"mission",
       {{"kind", "cruise_descent"}, {"cruise_segments", 50}, {"rta_s", 1500}}}};
  nlohmann::json f = e;
  f["mission"]["rta_s"] = 1530;
  nlohmann::json g = e;
  g["mission"]["cruise_segments"] = 70;
  EXPECT_EQ(MeshSignature(e), MeshSignature(f));
  EXPECT_NE(MeshSignature(e), MeshSignature(g));
}

}  // namespace
}  // namespace vertiplan::service
