#include "clients/cpp/plan_summary.h"

#include <gtest/gtest.h>

#include "tests/clients/cpp/scripted_server.h"

namespace vertiplan::client {
namespace {

using nlohmann::json;

TEST(PlanSummary, ReadsReportCertificateAndTrajectorySpan) {
  std::string why;
  auto job = ParseJob(json{{"id", "j1"},
                           {"state", "succeeded"},
                           {"result", testing::TwoPhaseResult()}},
                      &why);
  ASSERT_TRUE(job) << why;
  const PlanSummary s = Summarise(*job);
  EXPECT_EQ(s.status, "ok");
  EXPECT_EQ(s.iterations, 7);
  EXPECT_DOUBLE_EQ(*s.objective, 1234.5);
  EXPECT_DOUBLE_EQ(*s.energy_j, 5.0e6);
  EXPECT_DOUBLE_EQ(*s.duration_s, 1500.0);  // from t: 0 .. 1500
  EXPECT_EQ(s.certified, true);
  const std::string table = FormatSummary(s);
  EXPECT_NE(table.find("certificate passed"), std::string::npos) << table;
  EXPECT_NE(table.find("energy      5000 kJ"), std::string::npos) << table;
}

TEST(PlanSummary, FailedJobShowsErrorCodeAndDashes) {
  std::string why;
  auto job = ParseJob(json{{"id", "j2"},
                           {"state", "failed"},
                           {"result",
                            {{"request_id", "j2"},
                             {"status", "invalid_input"},
                             {"message", "bad"},
                             {"trajectory", json::object()},
                             {"report", json::object()},
                             {"certificate", {{"passed", false}}},
                             {"error", {{"code", "out_of_range"}}}}}},
                      &why);
  ASSERT_TRUE(job) << why;
  const PlanSummary s = Summarise(*job);
  EXPECT_EQ(s.error_code, "out_of_range");
  EXPECT_FALSE(s.objective.has_value());
  EXPECT_FALSE(s.duration_s.has_value());
  const std::string table = FormatSummary(s);
  EXPECT_NE(table.find("certificate FAILED"), std::string::npos) << table;
  EXPECT_NE(table.find("objective   -"), std::string::npos) << table;
}

TEST(Job, StatesAndParsing) {
  EXPECT_TRUE(IsTerminal(JobState::kExpired));
  EXPECT_FALSE(IsTerminal(JobState::kRunning));
  EXPECT_EQ(JobStateFromString("cancelled"), JobState::kCancelled);
  std::string why;
  EXPECT_FALSE(ParseJob(json{{"state", "queued"}}, &why));
  EXPECT_NE(why.find("id"), std::string::npos);
  auto j = ParseJob(json{{"id", "x"},
                         {"state", "running"},
                         {"progress", {{"iteration", 3}, {"objective", 2.5}}}},
                    &why);
  ASSERT_TRUE(j);
  EXPECT_EQ(j->iteration, 3);
  EXPECT_DOUBLE_EQ(*j->objective, 2.5);
}

}  // namespace
}  // namespace vertiplan::client
