#include "clients/cli/cli_commands.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/clients/cpp/scripted_server.h"

namespace vertiplan::cli {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

class CliCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vertiplan_cli_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    g_.url = srv_.url();
    srv_.on_get = [](const httplib::Request& req, httplib::Response& res) {
      if (req.matches[1] == "missing") {
        res.status = 404;
        res.set_content(
            client::testing::Problem(404, "not_found", "no such plan"),
            "application/problem+json");
        return;
      }
      res.set_content(json{{"id", req.matches[1].str()},
                           {"state", "succeeded"},
                           {"result", client::testing::TwoPhaseResult()}}
                          .dump(),
                      "application/json");
    };
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const json& j) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << j.dump();
    return p.string();
  }

  client::testing::ScriptedServer srv_;
  GlobalArgs g_;
  fs::path dir_;
  std::ostringstream out_, err_;
};

TEST_F(CliCommands, SubmitWaitPollsUntilDoneAndPrintsTable) {
  srv_.on_post = [](const httplib::Request&, httplib::Response& res) {
    res.status = 202;
    res.set_header("Location", "/v1/plans/p1");
    res.set_content(R"({"id":"p1","state":"running"})", "application/json");
  };
  const std::string req = Write("req.json", json{{"site_id", "VP-A"}});
  EXPECT_EQ(RunSubmit(g_, req, /*wait=*/true, 30, out_, err_), kExitOk)
      << err_.str();
  EXPECT_NE(out_.str().find("state       succeeded"), std::string::npos)
      << out_.str();
  EXPECT_NE(out_.str().find("iterations  7"), std::string::npos);
  const auto log = srv_.log();
  ASSERT_GE(log.size(), 2u);
  EXPECT_EQ(log[0].prefer.rfind("wait=", 0), 0u);
  EXPECT_EQ(log[1].path, "/v1/plans/p1");
}

TEST_F(CliCommands, SubmitProblemExitsThreeWithCode) {
  srv_.on_post = [](const httplib::Request&, httplib::Response& res) {
    res.status = 422;
    res.set_content(
        client::testing::Problem(422, "infeasible_input", "arrival too early"),
        "application/problem+json");
  };
  const std::string req = Write("req.json", json::object());
  EXPECT_EQ(RunSubmit(g_, req, false, 30, out_, err_), kExitDaemon);
  EXPECT_NE(err_.str().find("infeasible_input (HTTP 422): arrival too early"),
            std::string::npos)
      << err_.str();
}

TEST_F(CliCommands, SubmitRejectsUnreadableOrNonJsonFile) {
  EXPECT_EQ(
      RunSubmit(g_, (dir_ / "absent.json").string(), false, 1, out_, err_),
      kExitUsage);
  const fs::path bad = dir_ / "bad.json";
  std::ofstream(bad) << "{not json";
  EXPECT_EQ(RunSubmit(g_, bad.string(), false, 1, out_, err_), kExitUsage);
  EXPECT_TRUE(srv_.log().empty());
}

TEST_F(CliCommands, ResultWritesCsvAndGeoJson) {
  const std::string csv = (dir_ / "t.csv").string();
  const std::string geo = (dir_ / "t.geojson").string();
  SiteArgs site;
  site.site_file = Write("site.json", json{{"site",
                                            {{"lat_deg", 48.0},
                                             {"lon_deg", 11.0},
                                             {"elevation_m", 500.0},
                                             {"heading_deg", 270.0}}}});
  EXPECT_EQ(RunResult(g_, "p1", csv, geo, site, out_, err_), kExitOk)
      << err_.str();
  std::ifstream c(csv);
  std::string header;
  std::getline(c, header);
  EXPECT_EQ(header.rfind("phase,t,", 0), 0u) << header;
  int rows = 0;
  for (std::string line; std::getline(c, line);) ++rows;
  EXPECT_EQ(rows, 6);  // 3 samples in each of 2 phases
  json fc = json::parse(std::ifstream(geo));
  EXPECT_EQ(fc["features"].size(), 2u);
  EXPECT_DOUBLE_EQ(fc["vertiplan"]["site"]["heading_deg"].get<double>(), 270.0);
  // Heading 270 (westbound): the start is east of the site.
  EXPECT_GT(fc["features"][0]["geometry"]["coordinates"][0][0].get<double>(),
            11.0);
}

TEST_F(CliCommands, ResultGeoJsonWithoutSiteSaysHowToGiveOne) {
  SiteArgs none;
  EXPECT_EQ(
      RunResult(g_, "p1", "", (dir_ / "x.geojson").string(), none, out_, err_),
      kExitUsage);
  EXPECT_NE(err_.str().find("--lat"), std::string::npos);
  SiteArgs flags;
  flags.lat_deg = 10.0;
  flags.lon_deg = 20.0;
  EXPECT_EQ(
      RunResult(g_, "p1", "", (dir_ / "y.geojson").string(), flags, out_, err_),
      kExitOk);
  EXPECT_TRUE(fs::exists(dir_ / "y.geojson"));
}

TEST_F(CliCommands, ResultGeoJsonTakesTheJobsEchoedSiteReference) {
  srv_.on_get = [](const httplib::Request& req, httplib::Response& res) {
    res.set_content(json{{"id", req.matches[1].str()},
                         {"state", "succeeded"},
                         {"site", "VP-A"},  // the site id, not a reference
                         {"site_reference",
                          {{"lat_deg", -33.9},
                           {"lon_deg", 151.2},
                           {"elevation_m", 6.0},
                           {"heading_deg", 160.0}}},
                         {"result", client::testing::TwoPhaseResult()}}
                        .dump(),
                    "application/json");
  };
  const fs::path geo = dir_ / "echo.geojson";
  EXPECT_EQ(RunResult(g_, "p1", "", geo.string(), SiteArgs{}, out_, err_),
            kExitOk)
      << err_.str();
  json fc = json::parse(std::ifstream(geo));
  EXPECT_DOUBLE_EQ(fc["vertiplan"]["site"]["lat_deg"].get<double>(), -33.9);
  const json& end = fc["features"][1]["geometry"]["coordinates"].back();
  EXPECT_NEAR(end[1].get<double>(), -33.9, 1e-9);
  EXPECT_NEAR(end[2].get<double>(), 6.0, 1e-9);
}

TEST_F(CliCommands, StatusJsonAndNotFound) {
  g_.json = true;
  EXPECT_EQ(RunStatus(g_, "p9", out_, err_), kExitOk);
  EXPECT_EQ(json::parse(out_.str())["id"], "p9");
  EXPECT_EQ(RunStatus(g_, "missing", out_, err_), kExitDaemon);
  EXPECT_NE(err_.str().find("not_found"), std::string::npos);
}

TEST_F(CliCommands, CancelAndWatch) {
  srv_.on_delete = [](const httplib::Request& req, httplib::Response& res) {
    res.status = 202;
    res.set_content(
        json{{"id", req.matches[1].str()}, {"state", "cancelled"}}.dump(),
        "application/json");
  };
  EXPECT_EQ(RunCancel(g_, "p3", out_, err_), kExitOk);
  EXPECT_NE(out_.str().find("now cancelled"), std::string::npos);
  std::ostringstream w;
  EXPECT_EQ(RunWatch(g_, "p3", 10, w, err_), kExitOk);
  EXPECT_EQ(w.str().rfind("succeeded", 0), 0u) << w.str();
}

TEST_F(CliCommands, UnreachableDaemonExitsFour) {
  const int port = client::testing::UnusedPort();
  g_.url = "http://127.0.0.1:" + std::to_string(port);
  EXPECT_EQ(RunStatus(g_, "x", out_, err_), kExitTransport);
}

}  // namespace
}  // namespace vertiplan::cli
