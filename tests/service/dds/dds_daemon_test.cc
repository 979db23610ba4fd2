// The daemon's DDS side, as separate processes on loopback: the real
// `vertiplan serve` with real cruise_descent solves, and the real
// `vertiplan-dds` client. Queue-full shedding, which needs a controllable
// solve, is in dds_daemon_queue_test.cc.
#include <gtest/gtest.h>

#include <signal.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "tests/service/daemon_process.h"
#include "tests/service/dds/dds_test_util.h"

namespace vertiplan::service {
namespace {

using dds_testing::CommandRun;
using dds_testing::kClient;
using dds_testing::RunCommand;
using testing::DaemonProcess;

const std::string kExample = std::string(VERTIPLAN_SOURCE_DIR) +
                             "/proto/json/v1/examples/"
                             "cruise_descent_scenario1.json";

// Every DDS process of the tests runs with the loopback-only config, whatever
// the caller's environment holds.
const std::string kLoopbackUri = "CYCLONEDDS_URI=" + dds_testing::kLoopbackUri;

std::string Client() { return kLoopbackUri + " " + kClient; }

nlohmann::json Example() {
  std::ifstream in(kExample);
  std::stringstream s;
  s << in.rdbuf();
  return nlohmann::json::parse(s.str());
}

CommandRun Request(const nlohmann::json& body) {
  return dds_testing::RequestOverDds(body, 60);
}

bool LogHas(const DaemonProcess& d, const std::string& msg) {
  for (const auto& line : d.lines()) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object() && j.value("msg", "") == msg) return true;
  }
  return false;
}

std::vector<std::string> DdsServe(const std::string& sites,
                                  const std::string& id) {
  std::vector<std::string> args = {"--set", "dds_enabled=true", "--set",
                                   "dds_instance_id=" + id};
  if (!sites.empty()) {
    args.push_back("--set");
    args.push_back("dds_sites=" + sites);
  }
  return args;
}

TEST(DdsDaemon, RefusesToStartWithoutLoopbackConfig) {
  // Bounded by `timeout`: a daemon that wrongly started would be killed.
  CommandRun r = RunCommand(
      "CYCLONEDDS_URI= timeout 20 " + std::string(VERTIPLAN_BINARY_DIR) +
      "/service/vertiplan serve --listen 127.0.0.1:0 --set dds_enabled=true "
      "--log-output stdout 2>&1");
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_NE(r.exit_code, 124) << "the daemon started without a DDS config";
  EXPECT_NE(r.out.find("CYCLONEDDS_URI"), std::string::npos) << r.out;
}

TEST(DdsDaemon, RealSolveRoundTripLateJoinerAndInputError) {
  DaemonProcess d(DdsServe("VP-DDS", "rt"), {kLoopbackUri});
  ASSERT_GT(d.port(), 0);
  nlohmann::json req = Example();
  req["request_id"] = "dds-rt-1";
  req["site_id"] = "VP-DDS";
  CommandRun r = Request(req);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  auto res = nlohmann::json::parse(r.out);
  EXPECT_EQ(res["request_id"], "dds-rt-1");
  EXPECT_EQ(res["status"], "ok");
  EXPECT_EQ(res["certificate"]["passed"], true);
  EXPECT_FALSE(res["trajectory"].empty());

  // A fleet manager that joins after the result was published still gets it.
  CommandRun w =
      RunCommand(Client() + " watch --site VP-DDS --count 1 --timeout 20");
  ASSERT_EQ(w.exit_code, 0) << w.out;
  EXPECT_EQ(nlohmann::json::parse(w.out)["request_id"], "dds-rt-1");

  // The same id again is answered with the known result (idempotent).
  CommandRun again = Request(req);
  ASSERT_EQ(again.exit_code, 0) << again.out;
  EXPECT_EQ(nlohmann::json::parse(again.out)["report"], res["report"]);

  // Malformed: the same validation path as HTTP, answered with its code.
  nlohmann::json bad = req;
  bad["request_id"] = "dds-bad-1";
  bad["mission"]["rta_s"] = -5;
  bad["no_such_field"] = 1;
  CommandRun b = Request(bad);
  EXPECT_EQ(b.exit_code, 1) << b.out;
  auto problem = nlohmann::json::parse(b.out);
  EXPECT_EQ(problem["request_id"], "dds-bad-1");
  ASSERT_TRUE(problem.contains("errors")) << b.out;
  std::set<std::string> pointers;
  for (const auto& e : problem["errors"]) pointers.insert(e["pointer"]);
  EXPECT_TRUE(pointers.count("/mission/rta_s")) << b.out;
  EXPECT_TRUE(pointers.count("/no_such_field")) << b.out;

  EXPECT_EQ(d.StopWith(SIGTERM), 0);
  EXPECT_TRUE(LogHas(d, "dds transport stopped"));
}

TEST(DdsDaemon, DisjointSitesAnswerEachRequestExactlyOnce) {
  DaemonProcess a(DdsServe("VP-A", "shard-a"), {kLoopbackUri});
  DaemonProcess b(DdsServe("VP-B,VP-C", "shard-b"), {kLoopbackUri});
  ASSERT_GT(a.port(), 0);
  ASSERT_GT(b.port(), 0);
  nlohmann::json req = Example();
  int n = 0;
  for (const char* site : {"VP-A", "VP-B", "VP-C", "VP-A"}) {
    req["request_id"] = "shard-" + std::to_string(n++);
    req["site_id"] = site;
    CommandRun r = Request(req);
    EXPECT_EQ(r.exit_code, 0) << site << ": " << r.out;
  }
  ASSERT_EQ(a.StopWith(SIGTERM), 0);
  ASSERT_EQ(b.StopWith(SIGTERM), 0);
  // Each daemon logs every request it admitted; count them per instance.
  auto admitted = [](const DaemonProcess& d) {
    std::multiset<std::string> sites;
    for (const auto& line : d.lines()) {
      auto j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_object() && j.value("transport", "") == "dds" &&
          j.contains("site") && j.value("msg", "") == "request accepted") {
        sites.insert(j["site"].get<std::string>());
      }
    }
    return sites;
  };
  auto sa = admitted(a), sb = admitted(b);
  EXPECT_EQ(sa.size(), 2u);
  EXPECT_EQ(sa.count("VP-A"), 2u);
  EXPECT_EQ(sb.size(), 2u);
  EXPECT_EQ(sb.count("VP-B"), 1u);
  EXPECT_EQ(sb.count("VP-C"), 1u);
}

}  // namespace
}  // namespace vertiplan::service
