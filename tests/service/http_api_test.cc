// The HTTP layer in-process over real sockets on 127.0.0.1: the real api
// pipeline (validation, problem+json) and the test-double mission, for the
// scheduling behaviour that needs a controllable solve. The same paths with
// real solves are in plans_process_test.cc.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "service/api_pipeline.h"
#include "service/daemon.h"
#include "service/logging.h"
#include "service/openapi.h"
#include "tests/service/http_client.h"
#include "tests/service/step_mission.h"

namespace vertiplan::service {
namespace {

using testing::Body;
using testing::Connect;
using testing::Metric;
using testing::ParseMetrics;
using testing::PollUntilDone;
using testing::PostJson;
using testing::StepRequest;

class ServiceHttpApi : public ::testing::Test {
 protected:
  void Start(ServiceConfig c = {}) {
    logging::Configure("json", "warn", "stderr");
    c.listen = "127.0.0.1:0";
    if (c.workers == 0) c.workers = 1;
    daemon_ = std::make_unique<Daemon>(
        c, std::make_shared<ApiPipeline>(testing::Steps()));
    ASSERT_EQ(daemon_->Start(), "");
    client_ = Connect(daemon_->port());
  }
  void TearDown() override {
    if (daemon_) daemon_->Shutdown("test end");
  }
  httplib::Client& cli() { return *client_; }

  std::unique_ptr<Daemon> daemon_;
  std::unique_ptr<httplib::Client> client_;
};

void ExpectProblem(const httplib::Result& r, int status,
                   const std::string& code) {
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, status);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
  auto p = Body(r);
  ASSERT_TRUE(p.is_object()) << r->body;
  EXPECT_EQ(p["status"], status) << r->body;
  EXPECT_EQ(p["code"], code) << r->body;
  EXPECT_EQ(p["type"], "/problems/" + code);
  EXPECT_TRUE(p.contains("title"));
  EXPECT_TRUE(p.contains("request_id")) << r->body;
  EXPECT_EQ(r->get_header_value("X-Request-ID"), p.value("request_id", ""));
}

TEST_F(ServiceHttpApi, HealthVersionMissionsOpenApi) {
  Start();
  auto live = cli().Get("/health/live");
  ASSERT_TRUE(live);
  EXPECT_EQ(live->status, 200);
  auto ready = cli().Get("/health/ready");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 200);
  auto missions = cli().Get("/v1/missions");
  ASSERT_TRUE(missions);
  auto m = Body(missions);
  ASSERT_EQ(m["missions"].size(), 1u);
  EXPECT_EQ(m["missions"][0]["kind"], "test_steps");
  auto doc = cli().Get("/v1/openapi.json");
  ASSERT_TRUE(doc);
  EXPECT_EQ(doc->status, 200);
  auto served = Body(doc);
  std::ifstream in(VERTIPLAN_SOURCE_DIR "/proto/openapi/vertiplan.v1.json");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(served, nlohmann::json::parse(ss.str()));
  EXPECT_EQ(served["openapi"].get<std::string>().substr(0, 2), "3.");
  for (const char* path :
       {"/v1/plans", "/v1/plans/{id}", "/v1/missions", "/v1/version",
        "/v1/openapi.json", "/health/live", "/health/ready", "/metrics"}) {
    EXPECT_TRUE(served["paths"].contains(path)) << path;
  }
}

TEST_F(ServiceHttpApi, AsyncSubmitThenPoll) {
  Start();
  auto r = PostJson(cli(), StepRequest("async-1", 5, 2));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 202);
  EXPECT_EQ(r->get_header_value("Location"), "/v1/plans/async-1");
  EXPECT_EQ(r->get_header_value("X-Request-ID"), "async-1");
  auto job = PollUntilDone(cli(), "async-1");
  EXPECT_EQ(job["state"], "succeeded");
  EXPECT_EQ(job["result"]["status"], "ok");
  EXPECT_EQ(job["result"]["request_id"], "async-1");
  EXPECT_EQ(job["progress"]["iteration"], 5);
  EXPECT_TRUE(job["timings"].contains("queue_wait_s"));
  EXPECT_TRUE(job["timings"].contains("solve_s"));
}

TEST_F(ServiceHttpApi, PreferWaitAnswersInline) {
  Start();
  auto r = PostJson(cli(), StepRequest("sync-1", 3, 1),
                    {{"Prefer", "respond-async, wait=10"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Preference-Applied"), "wait=10");
  auto job = Body(r);
  EXPECT_EQ(job["state"], "succeeded");
  EXPECT_EQ(job["result"]["status"], "ok");
  // A wait shorter than the solve gives 202 and the job keeps running.
  auto slow = PostJson(cli(), StepRequest("sync-2", 100000, 2),
                       {{"Prefer", "wait=0.05"}});
  ASSERT_TRUE(slow);
  EXPECT_EQ(slow->status, 202);
  EXPECT_EQ(slow->get_header_value("Location"), "/v1/plans/sync-2");
  auto del = cli().Delete("/v1/plans/sync-2");
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 202);
  EXPECT_EQ(PollUntilDone(cli(), "sync-2")["state"], "cancelled");
}

TEST_F(ServiceHttpApi, WaitsNeverTakeTheLastConnectionThreads) {
  ServiceConfig c;
  c.http_threads = 3;  // one waiter at most
  c.workers = 2;
  Start(c);
  std::thread parked([&] {
    auto other = Connect(daemon_->port());
    PostJson(*other, StepRequest("park-1", 100000, 2), {{"Prefer", "wait=20"}});
  });
  for (int i = 0; i < 400 && daemon_->context().waiting.load() < 1; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_EQ(daemon_->context().waiting.load(), 1);
  auto r = PostJson(cli(), StepRequest("park-2", 100000, 2),
                    {{"Prefer", "wait=20"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 202);
  EXPECT_FALSE(r->has_header("Preference-Applied"));
  auto live = cli().Get("/health/live");
  ASSERT_TRUE(live);
  EXPECT_EQ(live->status, 200);
  EXPECT_EQ(cli().Delete("/v1/plans/park-1")->status, 202);
  EXPECT_EQ(cli().Delete("/v1/plans/park-2")->status, 202);
  parked.join();
}

TEST_F(ServiceHttpApi, GeneratedIdWhenAbsentAndHeaderIdUsed) {
  Start();
  auto r = PostJson(cli(), StepRequest("", 1, 0));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 202);
  std::string id = r->get_header_value("X-Request-ID");
  EXPECT_EQ(id.size(), 36u);
  EXPECT_EQ(PollUntilDone(cli(), id)["result"]["request_id"], id);
  auto h = PostJson(cli(), StepRequest("", 1, 0), {{"X-Request-ID", "hdr-7"}});
  ASSERT_TRUE(h);
  EXPECT_EQ(h->get_header_value("X-Request-ID"), "hdr-7");
  EXPECT_EQ(PollUntilDone(cli(), "hdr-7")["state"], "succeeded");
}

TEST_F(ServiceHttpApi, IdempotentRepeatAndConflict) {
  Start();
  auto body = StepRequest("idem-1", 2, 1);
  auto a = PostJson(cli(), body, {{"Prefer", "wait=10"}});
  ASSERT_TRUE(a);
  EXPECT_EQ(a->status, 200);
  auto b = PostJson(cli(), body);  // same id, same body: same job
  ASSERT_TRUE(b);
  EXPECT_EQ(b->status, 200);
  EXPECT_EQ(Body(b)["id"], "idem-1");
  EXPECT_EQ(Body(b)["created"], Body(a)["created"]);
  auto other = body;
  other["mission"]["steps"] = 3;
  auto c = PostJson(cli(), other);
  ExpectProblem(c, 409, "conflict");
  EXPECT_EQ(Body(c)["errors"][0]["pointer"], "/request_id");
  auto m = ParseMetrics(cli().Get("/metrics")->body);
  EXPECT_EQ(Metric(m,
                   "vertiplan_requests_total{outcome=\"accepted\","
                   "transport=\"http\"}"),
            1.0);
  EXPECT_EQ(Metric(m,
                   "vertiplan_requests_total{outcome=\"duplicate\","
                   "transport=\"http\"}"),
            1.0);
  EXPECT_EQ(Metric(m, "vertiplan_rejected_total{reason=\"conflict\"}"), 1.0);
}

TEST_F(ServiceHttpApi, EveryInputErrorStatusIsProblemJson) {
  ServiceConfig c;
  c.max_body_bytes = 2048;
  Start(c);
  ExpectProblem(cli().Post("/v1/plans", "{\"site_id\": ", "application/json"),
                400, "malformed_json");
  auto missing = PostJson(cli(), {{"request_id", "bad-1"},
                                  {"vehicle", "ehang184"},
                                  {"mission", {{"kind", "test_steps"}}}});
  ExpectProblem(missing, 400, "required");
  EXPECT_EQ(Body(missing)["errors"][0]["pointer"], "/site_id");
  EXPECT_EQ(Body(missing)["request_id"], "bad-1");
  auto several =
      PostJson(cli(), {{"site_id", 5},
                       {"vehicle", "ehang184"},
                       {"mission", {{"kind", "test_steps"}, {"steps", 0}}}});
  ExpectProblem(several, 400, "invalid_request");
  std::set<std::string> pointers;
  const auto several_body = Body(several);
  for (const auto& e : several_body["errors"]) pointers.insert(e["pointer"]);
  EXPECT_TRUE(pointers.count("/site_id")) << several->body;
  EXPECT_TRUE(pointers.count("/mission/steps")) << several->body;

  std::string big = StepRequest("big", 1, 0).dump();
  big.insert(big.size() - 1, ",\"pad\":\"" + std::string(4096, 'x') + "\"");
  auto too_large = cli().Post("/v1/plans", big, "application/json");
  ASSERT_TRUE(too_large);
  EXPECT_EQ(too_large->status, 413);
  EXPECT_EQ(Body(too_large)["code"], "too_large");

  auto impossible = StepRequest("imp-1", 1, 0);
  impossible["mission"]["impossible"] = true;
  auto r422 = PostJson(cli(), impossible);
  ExpectProblem(r422, 422, "infeasible_input");
  EXPECT_EQ(Body(r422)["errors"][0]["pointer"], "/mission/impossible");

  auto past = StepRequest("past-1", 1, 0);
  past["deadline"] = "2020-01-01T00:00:00Z";
  ExpectProblem(PostJson(cli(), past), 422, "deadline_passed");

  ExpectProblem(cli().Get("/v1/plans/no-such-job"), 404, "not_found");
  ExpectProblem(cli().Delete("/v1/plans/no-such-job"), 404, "not_found");
  auto route = cli().Get("/v2/nothing");
  ASSERT_TRUE(route);
  EXPECT_EQ(route->status, 404);
  EXPECT_EQ(Body(route)["code"], "not_found");
  // None of these was admitted.
  EXPECT_EQ(Body(cli().Get("/v1/plans"))["count"], 0);
}

TEST_F(ServiceHttpApi, QueueFullSheds503AndLosesNoAcceptedJob) {
  ServiceConfig c;
  c.workers = 1;
  c.queue_capacity = 2;
  c.retry_after_s = 3;
  Start(c);
  std::vector<std::string> accepted;
  int shed = 0;
  for (int i = 0; i < 6; ++i) {
    std::string id = "q-" + std::to_string(i);
    auto r = PostJson(cli(), StepRequest(id, 40, 2));
    ASSERT_TRUE(r);
    if (r->status == 202) {
      accepted.push_back(id);
    } else {
      ExpectProblem(r, 503, "queue_full");
      EXPECT_EQ(r->get_header_value("Retry-After"), "3");
      ++shed;
    }
    if (i == 0) {
      // Let the worker take the first job so the queue holds the next two.
      for (int k = 0; k < 1000; ++k) {
        if (Body(cli().Get("/v1/plans/q-0"))["state"] == "running") break;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
  }
  EXPECT_EQ(accepted.size(), 3u);
  EXPECT_EQ(shed, 3);
  for (const auto& id : accepted) {
    EXPECT_EQ(PollUntilDone(cli(), id)["state"], "succeeded") << id;
  }
  auto m = ParseMetrics(cli().Get("/metrics")->body);
  EXPECT_EQ(Metric(m, "vertiplan_rejected_total{reason=\"queue_full\"}"), 3.0);
  EXPECT_EQ(Metric(m,
                   "vertiplan_requests_total{outcome=\"succeeded\","
                   "transport=\"http\"}"),
            3.0);
}

TEST_F(ServiceHttpApi, IntegralFloatPriorityIsKept) {
  Start();
  auto r = StepRequest("prio-float", 1, 0);
  r["priority"] = 3.0;
  ASSERT_EQ(PostJson(cli(), r)->status, 202);
  auto job = PollUntilDone(cli(), "prio-float");
  EXPECT_EQ(job["priority"], 3);
  auto bad = StepRequest("prio-frac", 1, 0);
  bad["priority"] = 2.5;
  auto res = PostJson(cli(), bad);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400) << res->body;
}

TEST_F(ServiceHttpApi, ExpiresInQueueBehindALongJob) {
  Start();
  auto blocker = StepRequest("blocker", 100000, 2);
  blocker["priority"] = 10;
  ASSERT_EQ(PostJson(cli(), blocker)->status, 202);
  auto doomed = StepRequest("doomed", 1, 0);
  doomed["timeout_ms"] = 80;
  ASSERT_EQ(PostJson(cli(), doomed)->status, 202);
  auto job = PollUntilDone(cli(), "doomed", 5000);
  EXPECT_EQ(job["state"], "expired");
  EXPECT_FALSE(job.contains("result"));
  EXPECT_EQ(cli().Delete("/v1/plans/blocker")->status, 202);
  EXPECT_EQ(PollUntilDone(cli(), "blocker")["state"], "cancelled");
}

TEST_F(ServiceHttpApi, CancelDuringSolveStopsWithinAnIteration) {
  Start();
  ASSERT_EQ(PostJson(cli(), StepRequest("c-1", 100000, 5))->status, 202);
  nlohmann::json j;
  for (int i = 0; i < 400; ++i) {
    j = Body(cli().Get("/v1/plans/c-1"));
    if (j["progress"]["iteration"].get<int>() >= 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(j["state"], "running");
  auto del = cli().Delete("/v1/plans/c-1");
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 202);
  auto done = PollUntilDone(cli(), "c-1");
  EXPECT_EQ(done["state"], "cancelled");
  EXPECT_EQ(done["result"]["status"], "cancelled");
  EXPECT_LE(done["progress"]["iteration"].get<int>(),
            j["progress"]["iteration"].get<int>() + 2);
  // Cancelling a finished job changes nothing.
  auto again = cli().Delete("/v1/plans/c-1");
  EXPECT_EQ(again->status, 200);
  EXPECT_EQ(Body(again)["state"], "cancelled");
}

TEST_F(ServiceHttpApi, ListFiltersBySiteAndState) {
  Start();
  for (auto [id, site] : {std::pair{"l-1", "VP-A"}, std::pair{"l-2", "VP-B"},
                          std::pair{"l-3", "VP-A"}}) {
    ASSERT_EQ(
        PostJson(cli(), StepRequest(id, 1, 0, site), {{"Prefer", "wait=10"}})
            ->status,
        200);
  }
  auto a = Body(cli().Get("/v1/plans?site=VP-A&state=succeeded"));
  ASSERT_EQ(a["count"], 2);
  EXPECT_EQ(a["jobs"][0]["id"], "l-3");  // newest first
  EXPECT_EQ(a["jobs"][1]["id"], "l-1");
  EXPECT_FALSE(a["jobs"][0].contains("result"));
  EXPECT_EQ(Body(cli().Get("/v1/plans?state=failed"))["count"], 0);
  EXPECT_EQ(Body(cli().Get("/v1/plans?limit=1"))["count"], 1);
  auto bad = cli().Get("/v1/plans?state=done");
  ExpectProblem(bad, 400, "invalid_value");
  EXPECT_EQ(Body(bad)["errors"][0]["pointer"], "/state");
  ExpectProblem(cli().Get("/v1/plans?limit=0"), 400, "out_of_range");
}

TEST_F(ServiceHttpApi, MetricsExposeEveryFamily) {
  Start();
  ASSERT_EQ(PostJson(cli(), StepRequest("m-1", 3, 0), {{"Prefer", "wait=10"}})
                ->status,
            200);
  auto r = cli().Get("/metrics");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("Content-Type"),
            "text/plain; version=0.0.4; charset=utf-8");
  for (const char* fam :
       {"vertiplan_requests_total", "vertiplan_rejected_total",
        "vertiplan_queue_depth", "vertiplan_inflight_solves",
        "vertiplan_queue_wait_seconds", "vertiplan_solve_duration_seconds",
        "vertiplan_solver_iterations", "vertiplan_warmstart_cache_hits_total",
        "vertiplan_warmstart_cache_misses_total",
        "vertiplan_warmstart_cache_entries", "vertiplan_build_info"}) {
    EXPECT_NE(r->body.find(std::string("# TYPE ") + fam + " "),
              std::string::npos)
        << fam;
  }
  auto m = ParseMetrics(r->body);
  EXPECT_EQ(Metric(m,
                   "vertiplan_solve_duration_seconds_count{mission=\""
                   "test_steps\"}"),
            1.0);
  EXPECT_EQ(
      Metric(m, "vertiplan_solver_iterations_sum{mission=\"test_steps\"}"),
      3.0);
  EXPECT_EQ(Metric(m, "vertiplan_queue_wait_seconds_count"), 1.0);
  EXPECT_EQ(Metric(m, "vertiplan_warmstart_cache_misses_total"), 1.0);
  EXPECT_EQ(Metric(m, "vertiplan_warmstart_cache_entries"), 1.0);
  EXPECT_EQ(Metric(m, "vertiplan_inflight_solves"), 0.0);
  EXPECT_EQ(Metric(m, "vertiplan_queue_depth"), 0.0);
  bool build_info = false;
  for (const auto& [k, v] : m) {
    if (k.rfind("vertiplan_build_info{", 0) == 0) build_info = v == 1.0;
  }
  EXPECT_TRUE(build_info);
}

TEST_F(ServiceHttpApi, WarmStartHitOnRepeat) {
  Start();
  auto first =
      Body(PostJson(cli(), StepRequest("w-1", 8, 0), {{"Prefer", "wait=10"}}));
  EXPECT_EQ(first["result"]["warm_start"]["used"], false);
  auto repeat = StepRequest("w-2", 8, 0);
  auto second = Body(PostJson(cli(), repeat, {{"Prefer", "wait=10"}}));
  EXPECT_EQ(second["result"]["warm_start"]["used"], true);
  EXPECT_EQ(second["result"]["warm_start"]["source_request_id"], "w-1");
  EXPECT_EQ(second["warm_start"]["entry"], "VP-A/test_steps/w-1");
  auto m = ParseMetrics(cli().Get("/metrics")->body);
  EXPECT_EQ(Metric(m, "vertiplan_warmstart_cache_hits_total"), 1.0);
}

TEST_F(ServiceHttpApi, GracefulShutdownDrainsThenCancelsTheRest) {
  ServiceConfig c;
  c.workers = 1;
  c.drain_timeout_s = 0.3;
  Start(c);
  // Finishes within the drain timeout.
  ASSERT_EQ(PostJson(cli(), StepRequest("d-short", 5, 10))->status, 202);
  // Would run for minutes: cancelled at the drain timeout.
  ASSERT_EQ(PostJson(cli(), StepRequest("d-long", 100000, 2))->status, 202);
  ASSERT_EQ(PostJson(cli(), StepRequest("d-queued", 1, 0))->status, 202);
  std::thread stopper([&] { daemon_->Shutdown("test"); });
  // While draining: not ready, no intake, but polling still works.
  nlohmann::json ready;
  int ready_status = 0;
  for (int i = 0; i < 100; ++i) {
    auto r = cli().Get("/health/ready");
    if (!r) break;
    ready_status = r->status;
    if (ready_status == 503) {
      ready = Body(r);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_EQ(ready_status, 503);
  EXPECT_EQ(ready["reason"], "draining");
  auto refused = PostJson(cli(), StepRequest("d-late", 1, 0));
  if (refused) {  // the server may already have stopped
    ExpectProblem(refused, 503, "draining");
    EXPECT_TRUE(refused->has_header("Retry-After"));
  }
  stopper.join();
  auto& store = daemon_->context().store;
  EXPECT_EQ(store.Find("d-short")->CurrentState(), JobState::kSucceeded);
  EXPECT_EQ(store.Find("d-long")->CurrentState(), JobState::kCancelled);
  EXPECT_EQ(store.Find("d-queued")->CurrentState(), JobState::kCancelled);
  EXPECT_EQ(store.Find("d-late"), nullptr);
  EXPECT_FALSE(daemon_->context().Ready());
}

TEST_F(ServiceHttpApi, WarmStartSnapshotSurvivesRestart) {
  std::string path = ::testing::TempDir() + "/http-ws.json";
  std::remove(path.c_str());
  ServiceConfig c;
  c.warm_start_snapshot = true;
  c.warm_start_snapshot_path = path;
  Start(c);
  ASSERT_EQ(PostJson(cli(), StepRequest("s-1", 4, 0), {{"Prefer", "wait=10"}})
                ->status,
            200);
  daemon_->Shutdown("restart");
  Start(c);
  auto j =
      Body(PostJson(cli(), StepRequest("s-2", 4, 0), {{"Prefer", "wait=10"}}));
  EXPECT_EQ(j["result"]["warm_start"]["used"], true);
  EXPECT_EQ(j["result"]["warm_start"]["source_request_id"], "s-1");
}

}  // namespace
}  // namespace vertiplan::service
