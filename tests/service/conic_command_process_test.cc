// The real `vertiplan conic FILE [--settings JSON]` command: one JSON object
// on stdout, the exit code, and settings errors that name the field.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace vertiplan::service {
namespace {

struct CommandRun {
  int exit_code = -1;
  nlohmann::json out;
};

// Arguments are passed through the shell in single quotes (none contains
// one).
CommandRun Conic(const std::string& file, const std::string& settings = "") {
  std::string cmd = std::string("'") + VERTIPLAN_BINARY_DIR +
                    "/service/vertiplan' conic '" + file + "'";
  if (!settings.empty()) cmd += " --settings '" + settings + "'";
  cmd += " 2>/dev/null";
  CommandRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::string text;
  char buf[4096];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, p)) > 0) text.append(buf, got);
  const int st = pclose(p);
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = nlohmann::json::parse(text, nullptr, false);
  return r;
}

const std::string kHs21 =
    VERTIPLAN_TEST_DATA_DIR "/testsets/maros_meszaros/qpsoc/HS21.txt";

TEST(ConicCommand, SolvesAFileToItsReferenceObjective) {
  const CommandRun r = Conic(kHs21);
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_TRUE(r.out.is_object());
  EXPECT_EQ(r.out["status"], "solved");
  ASSERT_TRUE(r.out.contains("reference_objective"));
  const double ref = r.out["reference_objective"].get<double>();
  EXPECT_NEAR(r.out["objective"].get<double>(), ref, 1e-6 * std::abs(ref));
  EXPECT_GT(r.out["iterations"].get<int>(), 0);
  EXPECT_LT(r.out["primal_residual"].get<double>(), 1e-7);
  // HS21's variable bounds are single-entry orthant rows: eliminated by
  // default.
  EXPECT_GT(r.out["kkt_eliminated_rows"].get<int>(), 0);
}

TEST(ConicCommand, SettingsReachTheSolver) {
  // Without the bound elimination (a default) the bound rows stay in the
  // KKT matrix, with the same optimum.
  const CommandRun elim = Conic(kHs21);
  const CommandRun plain = Conic(kHs21, R"({"eliminate_bounds": false})");
  ASSERT_EQ(plain.exit_code, 0);
  EXPECT_EQ(plain.out["status"], "solved");
  EXPECT_EQ(plain.out["kkt_eliminated_rows"].get<int>(), 0);
  EXPECT_GT(elim.out["kkt_eliminated_rows"].get<int>(), 0);
  EXPECT_LT(elim.out["kkt_dim"].get<int>(), plain.out["kkt_dim"].get<int>());
  EXPECT_NEAR(elim.out["objective"].get<double>(),
              plain.out["objective"].get<double>(), 1e-8);
  const CommandRun capped = Conic(kHs21, R"({"max_iterations": 1})");
  EXPECT_EQ(capped.exit_code, 1);
  EXPECT_EQ(capped.out["status"], "max_iterations");
}

TEST(ConicCommand, BadSettingsNameTheField) {
  const CommandRun unknown = Conic(kHs21, R"({"tolerance": 1e-9})");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.out["status"], "invalid_input");
  EXPECT_NE(unknown.out["message"].get<std::string>().find("\"tolerance\""),
            std::string::npos);
  const CommandRun type = Conic(kHs21, R"({"eliminate_bounds": "yes"})");
  EXPECT_EQ(type.exit_code, 2);
  EXPECT_NE(type.out["message"].get<std::string>().find("eliminate_bounds"),
            std::string::npos);
  const CommandRun invalid = Conic(kHs21, R"({"tol_feas": -1})");
  EXPECT_EQ(invalid.exit_code, 2);
  EXPECT_NE(invalid.out["message"].get<std::string>().find("tol_feas"),
            std::string::npos);
  const CommandRun missing = Conic(kHs21 + ".does-not-exist");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.out["status"], "invalid_input");
}

}  // namespace
}  // namespace vertiplan::service
