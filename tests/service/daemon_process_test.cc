// The real binary, over real HTTP on 127.0.0.1: health, version, signals.
#include <httplib.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/service/daemon_process.h"

namespace vertiplan::service {
namespace {

using testing::DaemonProcess;

TEST(ServiceProcess, ServesHealthAndVersionThenStopsOnSigterm) {
  DaemonProcess d({"--workers", "1"});
  ASSERT_GT(d.port(), 0) << "daemon did not log its listen address";
  EXPECT_EQ(d.listening_line().value("address", ""),
            "http://127.0.0.1:" + std::to_string(d.port()));

  httplib::Client cli("127.0.0.1", d.port());
  cli.set_read_timeout(5, 0);
  auto live = cli.Get("/health/live");
  ASSERT_TRUE(live);
  EXPECT_EQ(live->status, 200);
  EXPECT_EQ(nlohmann::json::parse(live->body)["status"], "live");

  auto ready = cli.Get("/health/ready");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 200);
  EXPECT_EQ(nlohmann::json::parse(ready->body)["ready"], true);

  auto version = cli.Get("/v1/version");
  ASSERT_TRUE(version);
  EXPECT_EQ(version->status, 200);
  auto v = nlohmann::json::parse(version->body);
  EXPECT_EQ(v["version"], "0.1.0");
  EXPECT_FALSE(v["git_commit"].get<std::string>().empty());
  EXPECT_FALSE(v["build_type"].get<std::string>().empty());
  for (const char* dep : {"cpp-httplib", "nlohmann_json", "spdlog",
                          "prometheus-cpp", "eigen", "ipopt"}) {
    ASSERT_TRUE(v["dependencies"].contains(dep)) << dep;
    EXPECT_FALSE(v["dependencies"][dep].get<std::string>().empty()) << dep;
  }
  EXPECT_TRUE(version->has_header("X-Request-ID"));

  EXPECT_EQ(d.StopWith(SIGTERM), 0);
  bool stopped = false;
  for (const auto& line : d.lines()) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << "log line is not JSON: " << line;
    EXPECT_TRUE(j.contains("ts") && j.contains("level") && j.contains("msg"));
    if (j.value("msg", "") == "stopped") stopped = true;
  }
  EXPECT_TRUE(stopped);
}

TEST(ServiceProcess, ErrorsWithoutASolveAreProblemJson) {
  DaemonProcess d({"--max-body-bytes", "4096", "--workers", "1"});
  ASSERT_GT(d.port(), 0);
  httplib::Client cli("127.0.0.1", d.port());
  cli.set_read_timeout(5, 0);
  auto malformed = cli.Post("/v1/plans", "{", "application/json");
  ASSERT_TRUE(malformed);
  EXPECT_EQ(malformed->status, 400);
  EXPECT_EQ(malformed->get_header_value("Content-Type"),
            "application/problem+json");
  auto p = nlohmann::json::parse(malformed->body);
  EXPECT_EQ(p["code"], "malformed_json");
  EXPECT_EQ(p["request_id"], malformed->get_header_value("X-Request-ID"));

  auto unknown = cli.Post("/v1/plans",
                          R"({"request_id":"u-1","site_id":"VP-A",
                              "vehicle":"ehang184",
                              "mission":{"kind":"no_such_mission"}})",
                          "application/json");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 400);
  auto u = nlohmann::json::parse(unknown->body);
  EXPECT_EQ(u["code"], "unknown_mission_kind");
  EXPECT_EQ(u["errors"][0]["pointer"], "/mission/kind");
  EXPECT_EQ(u["request_id"], "u-1");
  EXPECT_EQ(unknown->get_header_value("X-Request-ID"), "u-1");

  auto big = cli.Post("/v1/plans", std::string(8192, ' '), "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  EXPECT_EQ(nlohmann::json::parse(big->body)["code"], "too_large");

  auto missing = cli.Get("/v1/plans/never-submitted");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_EQ(nlohmann::json::parse(missing->body)["code"], "not_found");

  auto metrics = cli.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_NE(
      metrics->body.find("vertiplan_rejected_total{reason=\"malformed\"} 1"),
      std::string::npos)
      << metrics->body;
  EXPECT_NE(
      metrics->body.find("vertiplan_rejected_total{reason=\"invalid\"} 1"),
      std::string::npos);
  EXPECT_NE(metrics->body.find("vertiplan_build_info{"), std::string::npos);

  auto doc = cli.Get("/v1/openapi.json");
  ASSERT_TRUE(doc);
  EXPECT_TRUE(nlohmann::json::parse(doc->body).contains("paths"));
  EXPECT_EQ(d.StopWith(SIGTERM), 0);
  // Every log line about a request carries its id.
  bool saw_u1 = false;
  for (const auto& line : d.lines()) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.value("path", "") == "/v1/plans") {
      EXPECT_FALSE(j.value("request_id", "").empty()) << line;
    }
    saw_u1 = saw_u1 || j.value("request_id", "") == "u-1";
  }
  EXPECT_TRUE(saw_u1);
}

TEST(ServiceProcess, SigintAlsoStopsCleanly) {
  DaemonProcess d;
  ASSERT_GT(d.port(), 0);
  EXPECT_EQ(d.StopWith(SIGINT), 0);
}

TEST(ServiceProcess, EnvironmentConfiguresTheDaemon) {
  DaemonProcess d({}, {"VERTIPLAN_QUEUE_CAPACITY=5", "VERTIPLAN_WORKERS=1"});
  ASSERT_GT(d.port(), 0);
  EXPECT_EQ(d.listening_line().value("queue_capacity", 0), 5);
  EXPECT_EQ(d.listening_line().value("workers", 0), 1);
  EXPECT_EQ(d.StopWith(SIGTERM), 0);
}

int RunToExit(const std::string& args, std::string* out) {
  // timeout: a daemon that wrongly starts must not hang the test.
  std::string cmd =
      std::string("timeout 20 " VERTIPLAN_BINARY_DIR "/service/vertiplan ") +
      args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  char buf[512];
  while (fgets(buf, sizeof buf, p)) *out += buf;
  int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ServiceProcess, CheckConfigValidatesAndExits) {
  std::string out;
  EXPECT_EQ(RunToExit("serve --check-config --workers 3", &out), 0) << out;
  EXPECT_NE(out.find("\"workers\": 3"), std::string::npos) << out;
  out.clear();
  EXPECT_EQ(RunToExit("serve --check-config --queue-capacity 0", &out), 2);
  EXPECT_NE(out.find("queue_capacity: must be in [1"), std::string::npos)
      << out;
}

TEST(ServiceProcess, PortInUseIsAClearStartupError) {
  DaemonProcess first;
  ASSERT_GT(first.port(), 0);
  std::string out;
  EXPECT_EQ(
      RunToExit("serve --listen 127.0.0.1:" + std::to_string(first.port()),
                &out),
      1);
  EXPECT_NE(out.find("cannot listen on 127.0.0.1:"), std::string::npos) << out;
  EXPECT_EQ(first.StopWith(SIGTERM), 0);
}

}  // namespace
}  // namespace vertiplan::service
