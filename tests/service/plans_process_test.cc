// The real `vertiplan serve` binary with real cruise_descent solves, over
// real HTTP on 127.0.0.1: sync and async solves, polling, idempotency and
// 409, 422 from the mission's physics check, warm-start handover on a
// perturbed repeat, cancel during a solve, expiry in the queue, metrics, and
// graceful shutdown with jobs in flight.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "tests/service/daemon_process.h"
#include "tests/service/http_client.h"

namespace vertiplan::service {
namespace {

using testing::Body;
using testing::Connect;
using testing::DaemonProcess;
using testing::Metric;
using testing::ParseMetrics;
using testing::PollUntilDone;
using testing::PostJson;

nlohmann::json CruiseDescent(const std::string& id) {
  std::ifstream in(VERTIPLAN_SOURCE_DIR
                   "/tests/service/data/cruise_descent.json");
  std::stringstream ss;
  ss << in.rdbuf();
  auto j = nlohmann::json::parse(ss.str());
  j["request_id"] = id;
  return j;
}

// Waits (bounded) until the job reports at least `iteration`.
nlohmann::json WaitForIteration(httplib::Client& c, const std::string& id,
                                int iteration) {
  nlohmann::json j;
  for (int i = 0; i < 3000; ++i) {
    auto r = c.Get("/v1/plans/" + id);
    if (r && r->status == 200) {
      j = Body(r);
      if (j["state"] != "queued" && j["state"] != "running") return j;
      if (j["progress"]["iteration"].get<int>() >= iteration) return j;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return j;
}

TEST(ServicePlansProcess, SyncAsyncIdempotencyWarmStartAndMetrics) {
  DaemonProcess d({"--workers", "2"});
  ASSERT_GT(d.port(), 0);
  auto cli = Connect(d.port());

  auto sync =
      PostJson(*cli, CruiseDescent("cd-sync"), {{"Prefer", "wait=120"}});
  ASSERT_TRUE(sync);
  ASSERT_EQ(sync->status, 200) << sync->body;
  auto job = Body(sync);
  EXPECT_EQ(job["state"], "succeeded");
  EXPECT_EQ(job["result"]["status"], "ok") << job["result"]["message"];
  EXPECT_EQ(job["result"]["certificate"]["passed"], true);
  EXPECT_EQ(job["result"]["warm_start"]["used"], false);
  int iterations = job["result"]["report"]["iterations"];
  EXPECT_GT(iterations, 0);
  EXPECT_EQ(job["progress"]["iteration"], iterations);
  EXPECT_GT(job["timings"]["solve_s"].get<double>(), 0.0);
  EXPECT_TRUE(job["timings"]["stages"].contains("conic_solve"));
  EXPECT_EQ(sync->get_header_value("X-Request-ID"), "cd-sync");

  // Same id and body: the same job, no second solve.
  auto again = PostJson(*cli, CruiseDescent("cd-sync"));
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 200);
  EXPECT_EQ(Body(again)["created"], job["created"]);
  // Same id, another body: 409.
  auto changed = CruiseDescent("cd-sync");
  changed["mission"]["rta_s"] = 1400;
  auto conflict = PostJson(*cli, changed);
  ASSERT_TRUE(conflict);
  EXPECT_EQ(conflict->status, 409);
  EXPECT_EQ(Body(conflict)["code"], "conflict");

  // Physically impossible: 20 km in 100 s exceeds the maximum speed.
  auto impossible = CruiseDescent("cd-fast");
  impossible["mission"]["rta_s"] = 100;
  auto r422 = PostJson(*cli, impossible);
  ASSERT_TRUE(r422);
  EXPECT_EQ(r422->status, 422) << r422->body;
  EXPECT_EQ(Body(r422)["code"], "infeasible_input");
  EXPECT_EQ(Body(r422)["errors"][0]["pointer"].get<std::string>().rfind(
                "/mission", 0),
            0u);

  // A perturbed repeat (same site, vehicle, kind and mesh) gets the first
  // result as its warm start; async this time, polled to the end.
  auto perturbed = CruiseDescent("cd-async");
  perturbed["mission"]["rta_s"] = 1510;
  auto async = PostJson(*cli, perturbed);
  ASSERT_TRUE(async);
  EXPECT_EQ(async->status, 202);
  EXPECT_EQ(async->get_header_value("Location"), "/v1/plans/cd-async");
  auto done = PollUntilDone(*cli, "cd-async", 120000);
  EXPECT_EQ(done["state"], "succeeded");
  EXPECT_EQ(done["result"]["status"], "ok");
  EXPECT_EQ(done["result"]["warm_start"]["used"], true);
  EXPECT_EQ(done["result"]["warm_start"]["source_request_id"], "cd-sync");

  auto m = ParseMetrics(cli->Get("/metrics")->body);
  EXPECT_EQ(Metric(m,
                   "vertiplan_requests_total{outcome=\"succeeded\","
                   "transport=\"http\"}"),
            2.0);
  EXPECT_EQ(Metric(m,
                   "vertiplan_requests_total{outcome=\"duplicate\","
                   "transport=\"http\"}"),
            1.0);
  EXPECT_EQ(Metric(m, "vertiplan_rejected_total{reason=\"conflict\"}"), 1.0);
  EXPECT_EQ(Metric(m, "vertiplan_rejected_total{reason=\"infeasible\"}"), 1.0);
  EXPECT_EQ(Metric(m,
                   "vertiplan_solve_duration_seconds_count{mission=\""
                   "cruise_descent\"}"),
            2.0);
  EXPECT_EQ(Metric(m,
                   "vertiplan_solver_iterations_count{mission=\""
                   "cruise_descent\"}"),
            2.0);
  EXPECT_GE(Metric(m,
                   "vertiplan_solver_iterations_sum{mission=\""
                   "cruise_descent\"}"),
            iterations);
  EXPECT_EQ(Metric(m, "vertiplan_warmstart_cache_hits_total"), 1.0);
  EXPECT_EQ(Metric(m, "vertiplan_warmstart_cache_misses_total"), 1.0);
  EXPECT_EQ(Metric(m, "vertiplan_warmstart_cache_entries"), 1.0);
  EXPECT_EQ(d.StopWith(SIGTERM), 0);
}

TEST(ServicePlansProcess, CancelDuringSolveAndExpiryInQueue) {
  DaemonProcess d({"--workers", "1"});
  ASSERT_GT(d.port(), 0);
  auto cli = Connect(d.port());
  // The paper mode's two-cycle never converges: up to 10000 iterations (about
  // a minute), so the cancel below lands mid-solve however fast the solver
  // gets (a finer robust mesh finished first in about 1 of 6 runs).
  auto blocker = CruiseDescent("cd-cancel");
  blocker["solver"] = {
      {"method", "scp"}, {"mode", "paper"}, {"max_iterations", 10000}};
  ASSERT_EQ(PostJson(*cli, blocker)->status, 202);
  // Running before the next job arrives: a job with a deadline would
  // otherwise be queued ahead of it (earliest deadline first).
  ASSERT_EQ(WaitForIteration(*cli, "cd-cancel", 1)["state"], "running");
  // Waits behind the running solve with a deadline it cannot make.
  auto doomed = CruiseDescent("cd-doomed");
  doomed["timeout_ms"] = 50;
  ASSERT_EQ(PostJson(*cli, doomed)->status, 202);

  // Expires while the one worker is busy with cd-cancel, before anything is
  // cancelled.
  auto expired = PollUntilDone(*cli, "cd-doomed");
  EXPECT_EQ(expired["state"], "expired");
  EXPECT_FALSE(expired.contains("result"));
  auto list = Body(cli->Get("/v1/plans?state=expired"));
  ASSERT_EQ(list["count"], 1);
  EXPECT_EQ(list["jobs"][0]["id"], "cd-doomed");

  auto running = WaitForIteration(*cli, "cd-cancel", 2);
  ASSERT_EQ(running["state"], "running");
  int at_cancel = running["progress"]["iteration"];
  auto del = cli->Delete("/v1/plans/cd-cancel");
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 202);
  auto cancelled = PollUntilDone(*cli, "cd-cancel");
  EXPECT_EQ(cancelled["state"], "cancelled");
  EXPECT_EQ(cancelled["result"]["status"], "cancelled");
  // Polled every SCP iteration: at most one more iteration (plus the one
  // in flight while the poll above answered).
  EXPECT_LE(cancelled["progress"]["iteration"].get<int>(), at_cancel + 2);
  EXPECT_EQ(d.StopWith(SIGTERM), 0);
}

// Outcome of each job as the daemon logged it ("solve finished" lines and
// cancellations of queued jobs are both in the job's final state).
std::map<std::string, std::string> Outcomes(const DaemonProcess& d) {
  std::map<std::string, std::string> out;
  for (const auto& line : d.lines()) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object() && j.value("msg", "") == "solve finished") {
      out[j.value("request_id", "")] = j.value("outcome", "");
    }
  }
  return out;
}

TEST(ServicePlansProcess, SigtermDrainsJobsInFlight) {
  DaemonProcess d({"--workers", "2", "--drain-timeout", "120"});
  ASSERT_GT(d.port(), 0);
  auto cli = Connect(d.port());
  ASSERT_EQ(PostJson(*cli, CruiseDescent("drain-1"))->status, 202);
  ASSERT_EQ(PostJson(*cli, CruiseDescent("drain-2"))->status, 202);
  WaitForIteration(*cli, "drain-1", 1);
  EXPECT_EQ(d.StopWith(SIGTERM, std::chrono::milliseconds(120000)), 0);
  auto outcomes = Outcomes(d);
  EXPECT_EQ(outcomes["drain-1"], "succeeded");
  EXPECT_EQ(outcomes["drain-2"], "succeeded");
}

TEST(ServicePlansProcess, SigtermCancelsWhatTheDrainTimeoutCannotFinish) {
  DaemonProcess d({"--workers", "1", "--drain-timeout", "0.2"});
  ASSERT_GT(d.port(), 0);
  auto cli = Connect(d.port());
  // The paper mode's two-cycle never meets (65): late-1 runs its whole
  // iteration budget, seconds, whatever the machine's speed.
  nlohmann::json slow = CruiseDescent("late-1");
  slow["solver"]["mode"] = "paper";
  slow["solver"]["max_iterations"] = 2000;
  ASSERT_EQ(PostJson(*cli, slow)->status, 202);
  ASSERT_EQ(PostJson(*cli, CruiseDescent("late-2"))->status, 202);
  WaitForIteration(*cli, "late-1", 1);
  EXPECT_EQ(d.StopWith(SIGTERM), 0);
  EXPECT_EQ(Outcomes(d)["late-1"], "cancelled");
  bool queued_cancelled = false;
  for (const auto& line : d.lines()) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    // late-2 never started: no "solve started" line for it.
    if (j.is_object() && j.value("msg", "") == "solve started") {
      EXPECT_NE(j.value("request_id", ""), "late-2");
    }
    if (j.is_object() && j.value("msg", "") == "stopped") {
      queued_cancelled = j.value("drained", true) == false;
    }
  }
  EXPECT_TRUE(queued_cancelled);
}

}  // namespace
}  // namespace vertiplan::service
