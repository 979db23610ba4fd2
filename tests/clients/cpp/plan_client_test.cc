#include "clients/cpp/plan_client.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "tests/clients/cpp/scripted_server.h"

namespace vertiplan::client {
namespace {

using nlohmann::json;
using testing::Problem;
using testing::ScriptedServer;

ClientOptions At(const ScriptedServer& s) {
  ClientOptions o;
  o.url = s.url();
  o.read_timeout_s = 5;
  return o;
}

TEST(ClientOptions, DefaultUrlFollowsEnvironment) {
  ::setenv("VERTIPLAN_URL", "http://127.0.0.1:9999", 1);
  EXPECT_EQ(DefaultUrl(), "http://127.0.0.1:9999");
  ::unsetenv("VERTIPLAN_URL");
  EXPECT_EQ(DefaultUrl(), "http://127.0.0.1:8080");
}

TEST(ClientOptions, ValidateNamesTheBadField) {
  ClientOptions o;
  o.url = "ftp://x";
  EXPECT_NE(o.Validate().find("url"), std::string::npos);
  o.url = "http://127.0.0.1:8080/v1";
  EXPECT_NE(o.Validate().find("path"), std::string::npos);
  o.url = "http://127.0.0.1:8080";
  EXPECT_EQ(o.Validate(), "");
  o.read_timeout_s = 0;
  EXPECT_NE(o.Validate().find("read_timeout_s"), std::string::npos);
  WaitOptions w;
  EXPECT_EQ(w.Validate(), "");
  w.backoff_factor = 0.5;
  EXPECT_NE(w.Validate().find("backoff_factor"), std::string::npos);
}

TEST(ClientError, ParsesProblemJson) {
  const std::string body =
      Problem(422, "infeasible_input", "arrival too early",
              json::array({{{"pointer", "/mission/rta_s"},
                            {"code", "infeasible_input"},
                            {"detail", "needs at least 720 s"}}}));
  const ClientError e = ErrorFromResponse(422, body, "");
  EXPECT_EQ(e.http_status, 422);
  EXPECT_EQ(e.code, "infeasible_input");
  EXPECT_EQ(e.detail, "arrival too early");
  EXPECT_EQ(e.request_id, "rq-1");
  ASSERT_EQ(e.errors.size(), 1u);
  EXPECT_EQ(e.errors[0].pointer, "/mission/rta_s");
  EXPECT_NE(e.ToString().find("/mission/rta_s"), std::string::npos);
  EXPECT_EQ(ErrorFromResponse(503, body, "3").retry_after_s, 3);
  const ClientError plain = ErrorFromResponse(502, "<html>bad gateway", "");
  EXPECT_EQ(plain.code, "http_502");
  EXPECT_NE(plain.detail.find("bad gateway"), std::string::npos);
}

TEST(Client, SubmitWithWaitSendsPreferAndReturnsFinishedJob) {
  ScriptedServer srv;
  srv.on_post = [](const httplib::Request& req, httplib::Response& res) {
    const json body = json::parse(req.body);
    res.status = 200;
    res.set_content(json{{"id", body["request_id"]},
                         {"state", "succeeded"},
                         {"result", testing::TwoPhaseResult()}}
                        .dump(),
                    "application/json");
  };
  Client c(At(srv));
  auto sub = c.Submit(json{{"request_id", "rq-1"}}, 3);
  ASSERT_TRUE(sub.ok()) << sub.error.ToString();
  EXPECT_EQ(sub.value->http_status, 200);
  EXPECT_EQ(sub.value->job.id, "rq-1");
  EXPECT_TRUE(sub.value->job.done());
  EXPECT_TRUE(sub.value->job.has_result());
  const auto log = srv.log();
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].prefer, "wait=3");
  EXPECT_EQ(json::parse(log[0].body)["request_id"], "rq-1");
}

TEST(Client, SubmitWithoutWaitGetsLocation) {
  ScriptedServer srv;
  srv.on_post = [](const httplib::Request&, httplib::Response& res) {
    res.status = 202;
    res.set_header("Location", "/v1/plans/abc");
    res.set_content(R"({"id":"abc","state":"queued"})", "application/json");
  };
  Client c(At(srv));
  auto sub = c.Submit(json::object());
  ASSERT_TRUE(sub.ok()) << sub.error.ToString();
  EXPECT_EQ(sub.value->http_status, 202);
  EXPECT_EQ(sub.value->location, "/v1/plans/abc");
  EXPECT_EQ(sub.value->job.state, JobState::kQueued);
  EXPECT_EQ(srv.log()[0].prefer, "");
}

TEST(Client, SubmitSurfacesProblemCodeAndDetail) {
  ScriptedServer srv;
  srv.on_post = [](const httplib::Request&, httplib::Response& res) {
    res.status = 400;
    res.set_content(Problem(400, "required", "site_id is required"),
                    "application/problem+json");
  };
  Client c(At(srv));
  auto sub = c.Submit(json::object());
  ASSERT_FALSE(sub.ok());
  EXPECT_EQ(sub.error.http_status, 400);
  EXPECT_EQ(sub.error.code, "required");
  EXPECT_EQ(sub.error.detail, "site_id is required");
}

TEST(Client, WaitPollsUntilTerminalAndReportsProgress) {
  ScriptedServer srv;
  std::atomic<int> polls{0};
  srv.on_get = [&](const httplib::Request& req, httplib::Response& res) {
    const int n = ++polls;
    json j = {{"id", req.matches[1].str()}};
    if (n == 1) {
      j["state"] = "queued";
    } else if (n < 5) {
      j["state"] = "running";
      j["progress"] = {{"iteration", n - 1}, {"objective", 100.0 / n}};
    } else {
      j["state"] = "succeeded";
      j["result"] = testing::TwoPhaseResult();
    }
    res.set_content(j.dump(), "application/json");
  };
  Client c(At(srv));
  WaitOptions w;
  w.initial_interval_s = 0.01;
  w.max_interval_s = 0.02;
  std::vector<Job> seen;
  auto done = c.Wait("job-7", w, [&](const Job& j) { seen.push_back(j); });
  ASSERT_TRUE(done.ok()) << done.error.ToString();
  EXPECT_EQ(done.value->state, JobState::kSucceeded);
  EXPECT_EQ(polls.load(), 5);
  ASSERT_EQ(seen.size(), 5u);  // queued, 3 x running (progress), succeeded
  EXPECT_EQ(seen[1].iteration, 1);
  EXPECT_EQ(seen[3].iteration, 3);
  EXPECT_EQ(srv.log()[0].path, "/v1/plans/job-7");
}

TEST(Client, WaitRetriesAfter503AndGivesUpAtTimeout) {
  ScriptedServer srv;
  std::atomic<int> polls{0};
  srv.on_get = [&](const httplib::Request&, httplib::Response& res) {
    if (++polls == 1) {
      res.status = 503;
      res.set_header("Retry-After", "0");
      res.set_content(Problem(503, "draining", "draining"),
                      "application/problem+json");
      return;
    }
    res.set_content(R"({"id":"j","state":"running"})", "application/json");
  };
  Client c(At(srv));
  WaitOptions w;
  w.initial_interval_s = 0.01;
  w.max_interval_s = 0.05;
  w.timeout_s = 0.3;
  auto done = c.Wait("j", w);
  ASSERT_FALSE(done.ok());
  EXPECT_EQ(done.error.code, "client_timeout");
  EXPECT_NE(done.error.detail.find("running"), std::string::npos);
  EXPECT_GE(polls.load(), 3);
}

TEST(Client, UnknownIdIs404Problem) {
  ScriptedServer srv;
  srv.on_get = [](const httplib::Request&, httplib::Response& res) {
    res.status = 404;
    res.set_content(Problem(404, "not_found", "no plan nope"),
                    "application/problem+json");
  };
  Client c(At(srv));
  auto got = c.Get("nope");
  ASSERT_FALSE(got.ok());
  EXPECT_EQ(got.error.code, "not_found");
  EXPECT_TRUE(got.error.from_daemon());
}

TEST(Client, CancelReturnsTheJobAfterwards) {
  ScriptedServer srv;
  srv.on_delete = [](const httplib::Request& req, httplib::Response& res) {
    res.status = 202;
    res.set_content(
        json{{"id", req.matches[1].str()}, {"state", "cancelled"}}.dump(),
        "application/json");
  };
  Client c(At(srv));
  auto got = c.Cancel("a b");  // escaped on the wire
  ASSERT_TRUE(got.ok()) << got.error.ToString();
  EXPECT_EQ(got.value->state, JobState::kCancelled);
  EXPECT_EQ(srv.log()[0].method, "DELETE");
  EXPECT_EQ(srv.log()[0].path, "/v1/plans/a b");  // httplib decodes %20
}

TEST(Client, ListReadsArrayOrJobsMember) {
  ScriptedServer srv;
  srv.on_list = [](const httplib::Request& req, httplib::Response& res) {
    EXPECT_EQ(req.get_param_value("site"), "VP-A");
    res.set_content(
        R"({"jobs":[{"id":"a","state":"queued"},{"id":"b","state":"failed"}]})",
        "application/json");
  };
  Client c(At(srv));
  auto got = c.List("VP-A");
  ASSERT_TRUE(got.ok()) << got.error.ToString();
  ASSERT_EQ(got.value->size(), 2u);
  EXPECT_EQ((*got.value)[1].state, JobState::kFailed);
}

TEST(Client, MalformedJobIsBadResponse) {
  ScriptedServer srv;
  srv.on_get = [](const httplib::Request&, httplib::Response& res) {
    res.set_content(R"({"id":"x","state":"sleeping"})", "application/json");
  };
  Client c(At(srv));
  auto got = c.Get("x");
  ASSERT_FALSE(got.ok());
  EXPECT_EQ(got.error.code, "bad_response");
  EXPECT_FALSE(got.error.from_daemon());
}

TEST(Client, UnreachableDaemonIsTransportError) {
  const int port = client::testing::UnusedPort();
  ClientOptions o;
  o.url = "http://127.0.0.1:" + std::to_string(port);
  o.connect_timeout_s = 1;
  Client c(o);
  auto got = c.Get("x");
  ASSERT_FALSE(got.ok());
  EXPECT_EQ(got.error.code, "transport");
  EXPECT_EQ(got.error.http_status, 0);
}

TEST(Client, InvalidOptionsFailEveryCall) {
  ClientOptions o;
  o.url = "127.0.0.1:8080";
  Client c(o);
  auto got = c.Get("x");
  ASSERT_FALSE(got.ok());
  EXPECT_EQ(got.error.code, "invalid_argument");
}

}  // namespace
}  // namespace vertiplan::client
