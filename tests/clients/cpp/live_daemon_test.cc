// The C++ client and vertiplan-cli against the real daemon on 127.0.0.1
// (ephemeral port), started by the service tests' DaemonProcess.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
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

// The shipped cruise_descent example with a fresh request id, as a file.
json Scenario1(const std::string& id) {
  std::ifstream in(VERTIPLAN_SOURCE_DIR
                   "/proto/json/v1/examples/cruise_descent_scenario1.json");
  json req = json::parse(in);
  req["request_id"] = id;
  return req;
}

TEST_F(LiveDaemon, ClientSolvesCruiseDescentWithProgress) {
  Client c = MakeClient();
  const json req = Scenario1("cpp-live-solve-1");
  auto sub = c.Submit(req, 5);
  ASSERT_TRUE(sub.ok()) << sub.error.ToString();
  std::vector<Job> updates;
  WaitOptions w;
  w.timeout_s = 300;
  auto done =
      c.Wait(sub.value->job.id, w, [&](const Job& j) { updates.push_back(j); });
  ASSERT_TRUE(done.ok()) << done.error.ToString();
  ASSERT_EQ(done.value->state, JobState::kSucceeded) << done.value->raw.dump();
  const json& r = done.value->result;
  EXPECT_EQ(r["status"], "ok") << r["message"];
  EXPECT_EQ(r["certificate"]["passed"], true);
  ASSERT_FALSE(updates.empty());
  EXPECT_TRUE(updates.back().done());
  // The request's arrival time and landing point hold on the samples.
  const json& phases = r["trajectory"]["phases"];
  ASSERT_EQ(phases.size(), 2u);
  EXPECT_NEAR(phases[1]["t"].back().get<double>() -
                  phases[0]["t"].front().get<double>(),
              req["mission"]["rta_s"].get<double>(), 1e-6);
  EXPECT_NEAR(phases[1]["x"].back().get<double>(), 20000.0, 1.0);
  EXPECT_NEAR(phases[1]["z"].back().get<double>(), 0.0, 1.0);
}

TEST_F(LiveDaemon, CliSubmitWaitThenExportsCsvAndGeoJson) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() /
                       ("vertiplan_cli_live_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string id = "cpp-live-cli-1";
  std::ofstream(dir / "req.json") << Scenario1(id).dump();
  const std::string cli = VERTIPLAN_BINARY_DIR "/clients/cli/vertiplan-cli";
  const std::string base = cli + " --url " + Url();
  auto [rc, out] = Run(base + " submit " + (dir / "req.json").string() +
                       " --wait --timeout 300");
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("certificate passed"), std::string::npos) << out;
  EXPECT_NE(out.find("duration    1500 s"), std::string::npos) << out;
  const fs::path csv = dir / "t.csv", geo = dir / "t.geojson";
  auto [rc2, out2] =
      Run(base + " result " + id + " --csv " + csv.string() + " --geojson " +
          geo.string() +
          " --lat 48.3538 --lon 11.7861 --elevation 453 --heading 260");
  ASSERT_EQ(rc2, 0) << out2;
  Client c = MakeClient();
  auto job = c.Get(id);
  ASSERT_TRUE(job.ok());
  const json& phases = job.value->result["trajectory"]["phases"];
  std::size_t nodes = 0;
  for (const auto& p : phases) nodes += p["t"].size();
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("phase,", 0), 0u) << header;
  for (const char* col : {",t", ",x", ",z", ",Vx", ",Vz"}) {
    EXPECT_NE((header + ",").find(std::string(col) + ","), std::string::npos)
        << col << " in " << header;
  }
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, nodes);
  const json fc = json::parse(std::ifstream(geo));
  ASSERT_EQ(fc["features"].size(), 2u);
  const json& last = fc["features"][1]["geometry"]["coordinates"].back();
  EXPECT_NEAR(last[0].get<double>(), 11.7861, 1e-6);  // lands on the site
  EXPECT_NEAR(last[1].get<double>(), 48.3538, 1e-6);
  EXPECT_NEAR(last[2].get<double>(), 453.0, 1.0);
  const json& first = fc["features"][0]["geometry"]["coordinates"].front();
  EXPECT_NEAR(first[2].get<double>(), 953.0, 1.0);  // 500 m above the site
  EXPECT_GT(first[0].get<double>(), 11.7861);       // heading 260: starts east
  EXPECT_NEAR(fc["features"][1]["properties"]["t_end_s"].get<double>(), 1500.0,
              1e-6);
  auto [rc3, out3] = Run(base + " watch " + id);
  EXPECT_EQ(rc3, 0) << out3;
  EXPECT_EQ(out3.rfind("succeeded", 0), 0u) << out3;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vertiplan::client
