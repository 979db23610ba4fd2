// The DDS transport against the real vertiplan-dds client, as separate
// processes on loopback. The intake here is a test double of the service's
// admission (the daemon's own DDS tests run real solves).
#include "service/dds/dds_transport.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "proto/dds/qos.h"
#include "tests/service/dds/dds_test_util.h"
#include "vertiplan_dds.h"

namespace vertiplan::service::dds {
namespace {

using dds_testing::CommandRun;
using dds_testing::kClient;
using dds_testing::RunCommand;
using dds_testing::WriteTemp;

void UseLoopbackConfig() {
  setenv("CYCLONEDDS_URI", dds_testing::kLoopbackUri.c_str(), 1);
}

// Records requests; answers each with a canned result from a worker thread,
// or at once with `immediate` when set.
class RecordingIntake : public DdsIntake {
 public:
  std::optional<nlohmann::json> Submit(const DdsRequest& r) override {
    std::lock_guard<std::mutex> lock(mu);
    requests.push_back(r);
    if (immediate) return *immediate;
    pending.push_back(r);
    return std::nullopt;
  }
  std::mutex mu;
  std::vector<DdsRequest> requests;
  std::vector<DdsRequest> pending;
  std::optional<nlohmann::json> immediate;
};

// Publishes a result for every pending request until stopped.
class Worker {
 public:
  Worker(DdsTransport* t, RecordingIntake* in) : t_(t), in_(in) {
    thread_ = std::thread([this] {
      while (!stop_) {
        std::vector<DdsRequest> todo;
        {
          std::lock_guard<std::mutex> lock(in_->mu);
          todo.swap(in_->pending);
        }
        for (const auto& r : todo) {
          t_->PublishResult(r.request_id, r.site_id,
                            {{"request_id", r.request_id},
                             {"status", "ok"},
                             {"message", "served by test double"},
                             {"report", {{"iterations", 3}}}});
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    });
  }
  ~Worker() {
    stop_ = true;
    thread_.join();
  }

 private:
  DdsTransport* t_;
  RecordingIntake* in_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::unique_ptr<DdsTransport> Make(const std::vector<std::string>& sites,
                                   DdsIntake* intake, const char* id) {
  DdsOptions o;
  o.instance_id = id;
  o.sites = sites;
  o.workers = 1;
  std::string error;
  auto t = DdsTransport::Create(o, intake, &error);
  EXPECT_NE(t, nullptr) << error;
  if (t) t->Start();
  return t;
}

TEST(DdsTransport, RefusesToStartWithoutLoopbackConfig) {
  unsetenv("CYCLONEDDS_URI");
  RecordingIntake intake;
  std::string error;
  auto t = DdsTransport::Create(DdsOptions{}, &intake, &error);
  EXPECT_EQ(t, nullptr);
  EXPECT_NE(error.find("CYCLONEDDS_URI"), std::string::npos);
  CommandRun r = RunCommand(kClient + " watch --site X --timeout 0.1 2>&1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("CYCLONEDDS_URI"), std::string::npos) << r.out;
  UseLoopbackConfig();
}

TEST(DdsTransport, RejectsBadOptions) {
  UseLoopbackConfig();
  DdsOptions o;
  o.sites = {"vp/*"};
  std::string error;
  RecordingIntake intake;
  EXPECT_EQ(DdsTransport::Create(o, &intake, &error), nullptr);
  EXPECT_NE(error.find("dds.sites"), std::string::npos) << error;
}

TEST(DdsTransport, RoundTripThroughTheClientProcess) {
  UseLoopbackConfig();
  RecordingIntake intake;
  auto t = Make({}, &intake, "rt");
  ASSERT_NE(t, nullptr);
  Worker w(t.get(), &intake);
  std::string file = WriteTemp({{"request_id", "rt-1"},
                                {"site_id", "VP-RT"},
                                {"mission", {{"kind", "cruise_descent"}}}});
  CommandRun r = RunCommand(kClient + " request " + file + " --timeout 20");
  std::remove(file.c_str());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["request_id"], "rt-1");
  EXPECT_EQ(j["status"], "ok");
  std::lock_guard<std::mutex> lock(intake.mu);
  ASSERT_EQ(intake.requests.size(), 1u);
  EXPECT_EQ(intake.requests[0].site_id, "VP-RT");
  EXPECT_EQ(intake.requests[0].mission_kind, "cruise_descent");
  EXPECT_EQ(intake.requests[0].client_id, "vertiplan-dds");
  EXPECT_EQ(nlohmann::json::parse(intake.requests[0].body_json)["request_id"],
            "rt-1");
}

TEST(DdsTransport, LateJoinerGetsPublishedResult) {
  UseLoopbackConfig();
  RecordingIntake intake;
  auto t = Make({}, &intake, "late");
  ASSERT_NE(t, nullptr);
  t->PublishResult("late-1", "VP-LATE",
                   {{"request_id", "late-1"}, {"status", "ok"}});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  CommandRun r =
      RunCommand(kClient + " watch --site VP-LATE --count 1 --timeout 20");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["request_id"], "late-1");
}

TEST(DdsTransport, ImmediateRejectionReachesTheClient) {
  UseLoopbackConfig();
  RecordingIntake intake;
  intake.immediate =
      nlohmann::json{{"status", "queue_full"}, {"message", "queue is full"}};
  auto t = Make({"VP-BUSY"}, &intake, "busy");
  ASSERT_NE(t, nullptr);
  std::string file =
      WriteTemp({{"request_id", "busy-1"}, {"site_id", "VP-BUSY"}});
  CommandRun r = RunCommand(kClient + " request " + file + " --timeout 20");
  std::remove(file.c_str());
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "queue_full");
}

TEST(DdsTransport, DisjointSitesAreServedExactlyOnce) {
  UseLoopbackConfig();
  RecordingIntake a_in, b_in;
  auto a = Make({"VP-A"}, &a_in, "shard-a");
  auto b = Make({"VP-B"}, &b_in, "shard-b");
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  Worker wa(a.get(), &a_in), wb(b.get(), &b_in);
  for (const char* site : {"VP-A", "VP-B", "VP-A"}) {
    std::string id =
        std::string("shard-") + site + "-" +
        std::to_string(a_in.requests.size() + b_in.requests.size());
    std::string file = WriteTemp({{"request_id", id}, {"site_id", site}});
    CommandRun r = RunCommand(kClient + " request " + file + " --timeout 20");
    std::remove(file.c_str());
    EXPECT_EQ(r.exit_code, 0) << r.out;
  }
  std::lock_guard<std::mutex> la(a_in.mu), lb(b_in.mu);
  EXPECT_EQ(a_in.requests.size(), 2u);
  EXPECT_EQ(b_in.requests.size(), 1u);
  for (const auto& r : a_in.requests) EXPECT_EQ(r.site_id, "VP-A");
  for (const auto& r : b_in.requests) EXPECT_EQ(r.site_id, "VP-B");
}

TEST(DdsTransport, StopUnregistersResults) {
  UseLoopbackConfig();
  RecordingIntake intake;
  auto t = Make({}, &intake, "stop");
  ASSERT_NE(t, nullptr);
  // An observer in this process reads the result instance's state.
  dds_entity_t pp =
      dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr);
  auto qos = proto::dds::ResultQos(DDS_SECS(120));
  dds_entity_t topic =
      dds_create_topic(pp, &vertiplan_dds_PlanResult_desc,
                       proto::dds::kResultTopic, qos.get(), nullptr);
  auto part = proto::dds::PartitionQos({"vp/VP-STOP"});
  dds_entity_t sub = dds_create_subscriber(pp, part.get(), nullptr);
  dds_entity_t reader = dds_create_reader(sub, topic, qos.get(), nullptr);
  ASSERT_GT(reader, 0);
  t->PublishResult("stop-1", "VP-STOP", {{"status", "ok"}});
  void* samples[4] = {nullptr};
  dds_sample_info_t infos[4];
  bool alive_seen = false;
  for (int i = 0; i < 200 && !alive_seen; ++i) {
    int n = dds_read(reader, samples, infos, 4, 4);
    for (int k = 0; k < n; ++k) {
      alive_seen |= infos[k].instance_state == DDS_IST_ALIVE;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(alive_seen);
  t->Stop();
  bool unregistered = false;
  for (int i = 0; i < 300 && !unregistered; ++i) {
    int n = dds_read(reader, samples, infos, 4, 4);
    for (int k = 0; k < n; ++k) {
      unregistered |= infos[k].instance_state == DDS_IST_NOT_ALIVE_NO_WRITERS;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(unregistered);
  dds_delete(pp);
}

}  // namespace
}  // namespace vertiplan::service::dds
