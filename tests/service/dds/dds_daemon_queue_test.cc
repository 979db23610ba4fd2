// Queue-full shedding over DDS: an in-process daemon with the real api
// pipeline and the test-double mission (a controllable solve), requests
// from real vertiplan-dds client processes on loopback.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <future>
#include <string>
#include <vector>

#include "service/api_pipeline.h"
#include "service/daemon.h"
#include "service/logging.h"
#include "tests/service/dds/dds_test_util.h"
#include "tests/service/step_mission.h"

namespace vertiplan::service {
namespace {

dds_testing::CommandRun Request(const std::string& id, int steps, int step_ms) {
  nlohmann::json body = {
      {"request_id", id},
      {"site_id", "VP-Q"},
      {"vehicle", "test"},
      {"mission",
       {{"kind", "test_steps"}, {"steps", steps}, {"step_ms", step_ms}}}};
  return dds_testing::RequestOverDds(body, 30);
}

TEST(DdsDaemonQueue, FullQueueAnswersBusyAndLosesNoAcceptedJob) {
  setenv("CYCLONEDDS_URI", dds_testing::kLoopbackUri.c_str(), 1);
  logging::Configure("json", "warn", "stderr");
  ServiceConfig c;
  c.listen = "127.0.0.1:0";
  c.workers = 1;
  c.queue_capacity = 1;
  c.dds_enabled = true;
  c.dds_instance_id = "queue-test";
  c.dds_sites = "VP-Q";
  Daemon daemon(c, std::make_shared<ApiPipeline>(testing::Steps()));
  ASSERT_EQ(daemon.Start(), "");

  // One long job occupies the worker, one waits in the queue; the rest are
  // shed with the busy code while those two still finish.
  auto first =
      std::async(std::launch::async, [] { return Request("q-long", 60, 20); });
  for (int i = 0; i < 400 && daemon.context().scheduler.inflight() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(daemon.context().scheduler.inflight(), 1);
  auto second =
      std::async(std::launch::async, [] { return Request("q-queued", 1, 0); });
  for (int i = 0; i < 400 && daemon.context().queue.size() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(daemon.context().queue.size(), 1u);
  for (int i = 0; i < 2; ++i) {
    dds_testing::CommandRun shed = Request("q-shed-" + std::to_string(i), 1, 0);
    EXPECT_EQ(shed.exit_code, 1) << shed.out;
    auto j = nlohmann::json::parse(shed.out, nullptr, false);
    ASSERT_TRUE(j.is_object()) << shed.out;
    EXPECT_EQ(j["code"], "queue_full") << shed.out;
  }
  dds_testing::CommandRun a = first.get(), b = second.get();
  EXPECT_EQ(a.exit_code, 0) << a.out;
  EXPECT_EQ(b.exit_code, 0) << b.out;
  EXPECT_EQ(nlohmann::json::parse(a.out)["status"], "ok");
  EXPECT_EQ(nlohmann::json::parse(b.out)["status"], "ok");
  std::string metrics = daemon.context().metrics.Serialize();
  EXPECT_NE(metrics.find("vertiplan_requests_total{outcome=\"accepted\","
                         "transport=\"dds\"} 2"),
            std::string::npos)
      << metrics;
  EXPECT_NE(metrics.find("vertiplan_dds_matched_endpoints"), std::string::npos);
  daemon.Shutdown("test end");
}

}  // namespace
}  // namespace vertiplan::service
