// The worker pool over the real api pipeline with a test-double mission.
#include "service/scheduler.h"

#include <gtest/gtest.h>

#include <thread>

#include "service/api_pipeline.h"
#include "service/metrics.h"
#include "service/warm_start_cache.h"
#include "tests/service/step_mission.h"

namespace vertiplan::service {
namespace {

using testing::StepRequest;
using testing::Steps;

struct Rig {
  explicit Rig(int workers, std::size_t capacity = 16)
      : queue(capacity),
        cache(8, 3600, &metrics),
        scheduler({workers, 60.0, true}, std::make_shared<ApiPipeline>(Steps()),
                  &queue, &metrics, &cache) {}

  std::shared_ptr<Job> Submit(nlohmann::json request, int priority = 0,
                              std::optional<int> deadline_ms = std::nullopt) {
    auto job = std::make_shared<Job>();
    job->id = request["request_id"];
    job->site = request["site_id"];
    job->vehicle = request["vehicle"];
    job->mission = request["mission"]["kind"];
    job->priority = priority;
    job->created = std::chrono::steady_clock::now();
    job->created_wall = std::chrono::system_clock::now();
    if (deadline_ms) {
      job->deadline = job->created + std::chrono::milliseconds(*deadline_ms);
    }
    job->seq = ++seq;
    job->request = std::move(request);
    EXPECT_TRUE(queue.TryPush(job));
    return job;
  }

  static bool WaitDone(const std::shared_ptr<Job>& job, int ms = 10000) {
    return job->WaitTerminal(std::chrono::steady_clock::now() +
                             std::chrono::milliseconds(ms));
  }

  Metrics metrics;
  JobQueue queue;
  WarmStartCache cache;
  Scheduler scheduler;
  std::uint64_t seq = 0;
};

TEST(ServiceScheduler, RunsJobAndRecordsResultProgressAndMetrics) {
  Rig rig(1);
  rig.scheduler.Start();
  auto job = rig.Submit(StepRequest("j1", 4, 1));
  ASSERT_TRUE(Rig::WaitDone(job));
  EXPECT_EQ(job->CurrentState(), JobState::kSucceeded);
  auto view = job->ToJson();
  EXPECT_EQ(view["result"]["status"], "ok");
  EXPECT_EQ(view["result"]["trajectory"]["iterations_done"], 4);
  EXPECT_EQ(view["progress"]["iteration"], 4);
  EXPECT_DOUBLE_EQ(view["progress"]["objective"].get<double>(), 0.25);
  EXPECT_EQ(view["result"]["warm_start"]["used"], false);
  EXPECT_GE(view["timings"]["solve_s"].get<double>(), 0.0);
  EXPECT_GE(view["timings"]["queue_wait_s"].get<double>(), 0.0);
  std::string text = rig.metrics.Serialize();
  EXPECT_NE(text.find("vertiplan_requests_total{outcome=\"succeeded\","
                      "transport=\"http\"} 1"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("vertiplan_solver_iterations_sum{mission=\"test_steps\"}"
                      " 4"),
            std::string::npos)
      << text;
  rig.scheduler.Stop();
}

TEST(ServiceScheduler, OneWorkerRunsByPriorityThenDeadline) {
  Rig rig(1);
  // Queue everything first, then start: the order is the queue's alone.
  auto low = rig.Submit(StepRequest("low", 1, 0), 0);
  auto late = rig.Submit(StepRequest("late", 1, 0), 5, 60000);
  auto early = rig.Submit(StepRequest("early", 1, 0), 5, 30000);
  rig.scheduler.Start();
  for (auto& j : {low, late, early}) ASSERT_TRUE(Rig::WaitDone(j));
  auto started = [](const std::shared_ptr<Job>& j) {
    std::lock_guard<std::mutex> l(j->mu);
    return *j->started;
  };
  EXPECT_LT(started(early), started(late));
  EXPECT_LT(started(late), started(low));
  rig.scheduler.Stop();
}

TEST(ServiceScheduler, CancelStopsRunningSolveWithinAnIteration) {
  Rig rig(1);
  rig.scheduler.Start();
  auto job = rig.Submit(StepRequest("long", 100000, 2));
  for (int i = 0; i < 500 && job->iteration.load() < 3; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_EQ(job->CurrentState(), JobState::kRunning);
  int at_cancel = job->iteration.load();
  EXPECT_TRUE(rig.scheduler.Cancel(job, "test"));
  ASSERT_TRUE(Rig::WaitDone(job));
  EXPECT_EQ(job->CurrentState(), JobState::kCancelled);
  // The handler polls once per iteration: at most one more step ran.
  EXPECT_LE(job->iteration.load(), at_cancel + 1);
  EXPECT_EQ(job->ToJson()["result"]["status"], "cancelled");
  EXPECT_FALSE(rig.scheduler.Cancel(job, "again"));
  rig.scheduler.Stop();
}

TEST(ServiceScheduler, CancelQueuedJobNeverRuns) {
  Rig rig(1);
  auto job = rig.Submit(StepRequest("queued", 1, 0));
  EXPECT_TRUE(rig.scheduler.Cancel(job, "client"));
  EXPECT_EQ(job->CurrentState(), JobState::kCancelled);
  EXPECT_EQ(rig.queue.size(), 0u);
  rig.scheduler.Start();
  rig.scheduler.Stop();
  EXPECT_EQ(job->ToJson()["error"], "client");
  EXPECT_FALSE(job->ToJson().contains("result"));
}

TEST(ServiceScheduler, JobExpiredInQueueIsNotSolved) {
  Rig rig(1);
  // Higher priority, so the one worker is busy while "doomed" waits.
  auto blocker = rig.Submit(StepRequest("blocker", 100000, 2), 1);
  auto doomed = rig.Submit(StepRequest("doomed", 1, 0), 0, 30);
  rig.scheduler.Start();
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  EXPECT_EQ(rig.scheduler.ExpireQueued(), 1);
  EXPECT_EQ(doomed->CurrentState(), JobState::kExpired);
  EXPECT_FALSE(doomed->ToJson().contains("result"));
  EXPECT_FALSE(doomed->ToJson()["timings"].contains("solve_s"));
  rig.scheduler.Cancel(blocker, "done");
  ASSERT_TRUE(Rig::WaitDone(blocker));
  EXPECT_NE(rig.metrics.Serialize().find(
                "vertiplan_rejected_total{reason=\"deadline\"} 1"),
            std::string::npos);
  rig.scheduler.Stop();
}

TEST(ServiceScheduler, DeadlineDuringSolveReturnsBestIterate) {
  Rig rig(1);
  rig.scheduler.Start();
  auto job = rig.Submit(StepRequest("tight", 100000, 2), 0, 200);
  ASSERT_TRUE(Rig::WaitDone(job));
  auto view = job->ToJson();
  EXPECT_EQ(view["result"]["status"], "deadline");
  EXPECT_EQ(job->CurrentState(), JobState::kSucceeded);
  EXPECT_GT(view["result"]["trajectory"]["iterations_done"].get<int>(), 0);
  EXPECT_EQ(view["result"]["certificate"]["passed"], false);
  rig.scheduler.Stop();
}

TEST(ServiceScheduler, ConvergedResultWarmStartsTheNextSameMeshRequest) {
  Rig rig(1);
  rig.scheduler.Start();
  auto first = rig.Submit(StepRequest("first", 10, 0));
  ASSERT_TRUE(Rig::WaitDone(first));
  EXPECT_EQ(rig.cache.size(), 1u);
  auto second = rig.Submit(StepRequest("second", 10, 0));
  ASSERT_TRUE(Rig::WaitDone(second));
  auto v = second->ToJson();
  EXPECT_EQ(v["result"]["warm_start"]["used"], true);
  EXPECT_EQ(v["result"]["warm_start"]["entry"], "VP-A/test_steps/first");
  // The cached trajectory of the first solve reached the handler.
  EXPECT_EQ(v["result"]["trajectory"]["seeded_from"]["iterations_done"], 10);
  EXPECT_EQ(v["result"]["trajectory"]["iterations_done"], 5);
  // Other site: no entry.
  auto other = rig.Submit(StepRequest("other", 10, 0, "VP-B"));
  ASSERT_TRUE(Rig::WaitDone(other));
  EXPECT_EQ(other->ToJson()["result"]["warm_start"]["used"], false);
  EXPECT_EQ(rig.metrics.cache_hits().Value(), 1.0);
  EXPECT_EQ(rig.metrics.cache_misses().Value(), 2.0);
  rig.scheduler.Stop();
}

TEST(ServiceScheduler, FailedSolveIsFailedAndNotCached) {
  Rig rig(1);
  rig.scheduler.Start();
  auto req = StepRequest("bad", 2, 0);
  req["mission"]["outcome"] = "no_solution";
  auto job = rig.Submit(req);
  ASSERT_TRUE(Rig::WaitDone(job));
  EXPECT_EQ(job->CurrentState(), JobState::kFailed);
  EXPECT_EQ(job->ToJson()["result"]["status"], "no_solution");
  EXPECT_EQ(rig.cache.size(), 0u);
  rig.scheduler.Stop();
}

TEST(ServiceScheduler, CancelAllDrainsQueueAndStopsRunning) {
  Rig rig(2);
  rig.scheduler.Start();
  std::vector<std::shared_ptr<Job>> jobs;
  for (int i = 0; i < 5; ++i) {
    jobs.push_back(rig.Submit(StepRequest("j" + std::to_string(i), 100000, 2)));
  }
  for (int i = 0; i < 500 && rig.scheduler.inflight() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_FALSE(rig.scheduler.WaitIdle(std::chrono::steady_clock::now() +
                                      std::chrono::milliseconds(20)));
  rig.scheduler.CancelAll("shutdown");
  EXPECT_TRUE(rig.scheduler.WaitIdle(std::chrono::steady_clock::now() +
                                     std::chrono::seconds(10)));
  for (auto& j : jobs) EXPECT_EQ(j->CurrentState(), JobState::kCancelled);
  rig.scheduler.Stop();
}

TEST(ServiceScheduler, ResultStatusMapsToJobState) {
  EXPECT_EQ(StateForResultStatus("ok"), JobState::kSucceeded);
  EXPECT_EQ(StateForResultStatus("not_converged"), JobState::kSucceeded);
  EXPECT_EQ(StateForResultStatus("deadline"), JobState::kSucceeded);
  EXPECT_EQ(StateForResultStatus("cancelled"), JobState::kCancelled);
  EXPECT_EQ(StateForResultStatus("no_solution"), JobState::kFailed);
  EXPECT_EQ(StateForResultStatus("internal"), JobState::kFailed);
  EXPECT_EQ(StateForResultStatus("invalid_input"), JobState::kFailed);
}

}  // namespace
}  // namespace vertiplan::service
