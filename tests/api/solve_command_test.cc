// `vertiplan solve` through the real executable.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "api/mission_catalog.h"
#include "api/mission_kinds.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kBinary =
    std::string(VERTIPLAN_BINARY_DIR) + "/service/vertiplan";

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CommandRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

class ApiSolveCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vertiplan_solve_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  CommandRun Solve(const std::string& args,
                   const std::string& stdin_text = "") {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    std::string cmd = "'" + kBinary + "' solve " + args + " >'" + out.string() +
                      "' 2>'" + err.string() + "'";
    if (!stdin_text.empty()) {
      cmd += " <'" + Write("stdin.json", stdin_text).string() + "'";
    } else {
      cmd += " </dev/null";
    }
    const int status = std::system(cmd.c_str());
    CommandRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = Slurp(out);
    r.err = Slurp(err);
    return r;
  }

  fs::path dir_;
};

json Request(const std::string& kind) {
  return {{"request_id", "cli-1"},
          {"site_id", "EDDF-25R"},
          {"vehicle", "ehang184"},
          {"mission", {{"kind", kind}}}};
}

TEST_F(ApiSolveCommand, UnknownKindPrintsOnlyTheProblemAndExits3) {
  const auto req = Write("r.json", Request("teleport").dump());
  const CommandRun r = Solve("'" + req.string() + "'");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const json j = json::parse(r.out);  // stdout is exactly one JSON document
  EXPECT_EQ(j["code"], "unknown_mission_kind");
  EXPECT_EQ(j["status"], 400);
  EXPECT_EQ(j["request_id"], "cli-1");
  EXPECT_EQ(j["errors"][0]["pointer"], "/mission/kind");
  EXPECT_NE(r.err.find("cli-1"), std::string::npos);  // logs on stderr
}

TEST_F(ApiSolveCommand, DocumentedKindWithoutHandlerExits4) {
  // Until a mission's handler is registered, its documented kind is refused
  // with not_implemented, never answered with a made-up plan.
  std::string missing;
  for (auto kind : vertiplan::api::kDocumentedMissionKinds) {
    if (vertiplan::api::BuiltinMissions().Find(kind) == nullptr) {
      missing = std::string(kind);
      break;
    }
  }
  if (missing.empty()) {
    // Every documented kind has a handler: the refusal path is unreachable
    // in the product, and RunPlan tests cover it with a test catalog.
    EXPECT_EQ(vertiplan::api::BuiltinMissions().All().size(),
              vertiplan::api::kDocumentedMissionKinds.size());
    return;
  }
  const auto req = Write("r.json", Request(missing).dump());
  const CommandRun r = Solve("'" + req.string() + "'");
  EXPECT_EQ(r.exit_code, 4) << r.out;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["code"], "not_implemented");
  EXPECT_EQ(j["status"], 501);
  EXPECT_EQ(j["errors"][0]["pointer"], "/mission/kind");
}

TEST_F(ApiSolveCommand, MalformedJsonIsAProblemWithExit3) {
  const auto req = Write("r.json", "{\"site_id\": \"x\",");
  const CommandRun r = Solve("'" + req.string() + "'");
  EXPECT_EQ(r.exit_code, 3);
  const json j = json::parse(r.out);
  EXPECT_EQ(j["code"], "malformed_json");
  EXPECT_EQ(j["type"], "/problems/malformed_json");
}

TEST_F(ApiSolveCommand, ValidationListsEveryViolation) {
  json bad = Request("teleport");
  bad["priority"] = 1000;
  bad["extra"] = true;
  const auto req = Write("r.json", bad.dump());
  const CommandRun r = Solve("'" + req.string() + "'");
  EXPECT_EQ(r.exit_code, 3);
  const json j = json::parse(r.out);
  EXPECT_EQ(j["code"], "invalid_request");
  EXPECT_EQ(j["errors"].size(), 3u) << j.dump(2);
}

TEST_F(ApiSolveCommand, UnreadableFileExits66WithAProblem) {
  const CommandRun r = Solve("'" + (dir_ / "missing.json").string() + "'");
  EXPECT_EQ(r.exit_code, 66);
  const json j = json::parse(r.out);
  EXPECT_EQ(j["code"], "io_error");
  EXPECT_NE(r.err.find("missing.json"), std::string::npos);
}

TEST_F(ApiSolveCommand, ReadsStdinWithDash) {
  const CommandRun r = Solve("-", Request("teleport").dump());
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(json::parse(r.out)["code"], "unknown_mission_kind");
}

TEST_F(ApiSolveCommand, OutWritesTheFileAndLeavesStdoutEmpty) {
  const auto req = Write("r.json", Request("teleport").dump());
  const fs::path out = dir_ / "response.json";
  const CommandRun r =
      Solve("'" + req.string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(json::parse(Slurp(out))["code"], "unknown_mission_kind");
}

TEST_F(ApiSolveCommand, NoCsvForARequestRefusedBeforeSolving) {
  const auto req = Write("r.json", Request("teleport").dump());
  const fs::path csv = dir_ / "plan.csv";
  const CommandRun r =
      Solve("'" + req.string() + "' --csv '" + csv.string() + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_FALSE(fs::exists(csv));
  EXPECT_EQ(json::parse(r.out)["code"], "unknown_mission_kind");
}

TEST_F(ApiSolveCommand, UnwritableOutExits73) {
  const auto req = Write("r.json", Request("teleport").dump());
  const CommandRun r =
      Solve("'" + req.string() + "' --out '" +
            (dir_ / "no" / "such" / "dir.json").string() + "'");
  EXPECT_EQ(r.exit_code, 73) << r.err;
}

TEST_F(ApiSolveCommand, HelpDocumentsOptionsAndExitCodes) {
  const CommandRun r = Solve("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--out"), std::string::npos);
  EXPECT_NE(r.out.find("--csv"), std::string::npos);
  EXPECT_NE(r.out.find("Exit codes"), std::string::npos);
}

TEST_F(ApiSolveCommand, MissingRequestArgumentIsAUsageError) {
  const CommandRun r = Solve("");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(r.out.empty() || r.out.find('{') == std::string::npos);
}

}  // namespace
