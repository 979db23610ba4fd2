// The C++ client and vertiplan-cli against the real daemon on 127.0.0.1
// (ephemeral port), started by the service tests' DaemonProcess.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <thread>

#include "clients/cpp/plan_client.h"
#include "tests/service/daemon_process.h"

namespace vertiplan::client {
namespace {

using nlohmann::json;

class LiveDaemon : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ::setenv("CYCLONEDDS_URI",
             "file://" VERTIPLAN_SOURCE_DIR
             "/deploy/config/cyclonedds-loopback.xml",
             1);
    daemon_ = new service::testing::DaemonProcess({"--workers", "1"});
  }
  static void TearDownTestSuite() {
    delete daemon_;
    daemon_ = nullptr;
  }
  void SetUp() override {
    ASSERT_GT(daemon_->port(), 0) << "daemon did not start";
  }

  static std::string Url() {
    return "http://127.0.0.1:" + std::to_string(daemon_->port());
  }
  static Client MakeClient() {
    ClientOptions o;
    o.url = Url();
    return Client(o);
  }
  // Runs a shell command line; its exit code and combined output.
  static std::pair<int, std::string> Run(const std::string& cmd) {
    std::string out;
    FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
    std::array<char, 512> buf{};
    while (std::fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
    const int st = ::pclose(p);
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
  }

  // vertiplan_requests_total{transport="http",outcome="invalid"}, 0 if absent.
  static double InvalidCount(Client& c) {
    auto m = c.GetRaw("/metrics");
    if (!m.ok()) return -1;
    std::istringstream in(m.value->body);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("vertiplan_requests_total{", 0) == 0 &&
          line.find("outcome=\"invalid\"") != std::string::npos &&
          line.find("transport=\"http\"") != std::string::npos) {
        return std::stod(line.substr(line.rfind(' ') + 1));
      }
    }
    return 0;
  }

  static service::testing::DaemonProcess* daemon_;
};
service::testing::DaemonProcess* LiveDaemon::daemon_ = nullptr;

TEST_F(LiveDaemon, HealthVersionMissionsAndMetrics) {
  Client c = MakeClient();
  auto live = c.GetRaw("/health/live");
  ASSERT_TRUE(live.ok()) << live.error.ToString();
  EXPECT_EQ(live.value->http_status, 200);
  int ready = 0;
  for (int i = 0; i < 200 && ready != 200; ++i) {  // bounded: 10 s
    auto r = c.GetRaw("/health/ready");
    ASSERT_TRUE(r.ok());
    ready = r.value->http_status;
    if (ready != 200)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(ready, 200);
  auto version = c.Version();
  ASSERT_TRUE(version.ok()) << version.error.ToString();
  EXPECT_TRUE(version.value->is_object());
  EXPECT_TRUE(c.Missions().ok());
  auto metrics = c.GetRaw("/metrics");
  ASSERT_TRUE(metrics.ok());
  EXPECT_NE(metrics.value->body.find("# TYPE vertiplan_queue_depth gauge"),
            std::string::npos);
}

TEST_F(LiveDaemon, RejectedRequestSurfacesCodePointerAndRequestId) {
  Client c = MakeClient();
  const json request = {{"request_id", "client-live-1"},
                        {"site_id", "VP-A"},
                        {"vehicle", "ehang184"},
                        {"mission", {{"kind", "no_such_kind"}}}};
  const double before = InvalidCount(c);
  auto sub = c.Submit(request, 2);
  ASSERT_FALSE(sub.ok());
  EXPECT_EQ(InvalidCount(c), before + 1);
  EXPECT_TRUE(sub.error.http_status == 400 || sub.error.http_status == 422)
      << sub.error.ToString();
  EXPECT_EQ(sub.error.code, "unknown_mission_kind");
  EXPECT_EQ(sub.error.request_id, "client-live-1");
  bool pointer = false;
  for (const auto& e : sub.error.errors)
    pointer |= e.pointer == "/mission/kind";
  EXPECT_TRUE(pointer) << sub.error.ToString();
}

TEST_F(LiveDaemon, UnknownIdIsNotFoundForGetAndCancel) {
  Client c = MakeClient();
  auto got = c.Get("no-such-plan");
  ASSERT_FALSE(got.ok());
  EXPECT_EQ(got.error.http_status, 404);
  EXPECT_EQ(got.error.code, "not_found");
  auto cancelled = c.Cancel("no-such-plan");
  ASSERT_FALSE(cancelled.ok());
  EXPECT_EQ(cancelled.error.code, "not_found");
  auto list = c.List("VP-A", "succeeded");
  ASSERT_TRUE(list.ok()) << list.error.ToString();
}

TEST_F(LiveDaemon, CliExitCodesAndUrlFromEnvironment) {
  const std::string cli = VERTIPLAN_BINARY_DIR "/clients/cli/vertiplan-cli";
  auto [rc, out] = Run(cli + " --url " + Url() + " status no-such-plan");
  EXPECT_EQ(rc, 3) << out;
  EXPECT_NE(out.find("not_found (HTTP 404)"), std::string::npos) << out;
  auto [rc2, out2] = Run("VERTIPLAN_URL=" + Url() + " " + cli + " --json list");
  EXPECT_EQ(rc2, 0) << out2;
  EXPECT_TRUE(json::parse(out2, nullptr, false).is_array()) << out2;
  auto [rc3, out3] =
      Run(cli + " --url " + Url() +
          " submit " VERTIPLAN_SOURCE_DIR
          "/tests/clients/data/unknown_kind_request.json --wait");
  EXPECT_EQ(rc3, 3) << out3;
  EXPECT_NE(out3.find("unknown_mission_kind"), std::string::npos) << out3;
  EXPECT_NE(out3.find("/mission/kind"), std::string::npos) << out3;
}

}  // namespace
}  // namespace vertiplan::client
