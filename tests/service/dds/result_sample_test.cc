#include "service/dds/result_sample.h"

#include <gtest/gtest.h>

#include <cstring>

namespace vertiplan::service::dds {
namespace {

TEST(WireStatus, MapsTheRegistry) {
  EXPECT_EQ(WireStatusOf("ok"), WireStatus::kOk);
  EXPECT_EQ(WireStatusOf("out_of_range"), WireStatus::kInvalidInput);
  EXPECT_EQ(WireStatusOf("malformed_json"), WireStatus::kInvalidInput);
  EXPECT_EQ(WireStatusOf("no_solution"), WireStatus::kNoSolution);
  EXPECT_EQ(WireStatusOf("deadline"), WireStatus::kTimeout);
  EXPECT_EQ(WireStatusOf("cancelled"), WireStatus::kCancelled);
  EXPECT_EQ(WireStatusOf("queue_full"), WireStatus::kRejectedBusy);
  EXPECT_EQ(WireStatusOf("something_else"), WireStatus::kInternal);
  EXPECT_STREQ(WireStatusName(WireStatus::kRejectedBusy), "rejected_busy");
}

TEST(ResultSample, CarriesTypedSamplesAndTheFullJson) {
  nlohmann::json response = {
      {"request_id", "r-1"},
      {"status", "ok"},
      {"message", "converged"},
      {"report", {{"objective", 12.5}, {"iterations", 7}}},
      {"certificate", {{"passed", true}, {"terminal_position_error_m", 0.01}}},
      {"trajectory",
       {{"phases",
         {{{"name", "cruise"},
           {"t", {0.0, 1.0, 2.0}},
           {"x", {0.0, 10.0, 20.0}},
           {"z", {100.0, 100.0, 99.0}},
           {"Vx", {10.0, 10.0, 10.0}},
           {"controls", {{1.0, 2.0}, {3.0, 4.0}, {5.0, 6.0}}}}}}}}};
  ResultSample s("r-1", "VP-A", response);
  const auto* w = s.get();
  EXPECT_STREQ(w->request_id, "r-1");
  EXPECT_STREQ(w->site_id, "VP-A");
  EXPECT_EQ(w->status_code, 0);
  EXPECT_STREQ(w->status, "ok");
  EXPECT_STREQ(w->message, "converged");
  EXPECT_DOUBLE_EQ(w->objective, 12.5);
  EXPECT_EQ(w->iterations, 7);
  EXPECT_TRUE(w->certificate.passed);
  ASSERT_EQ(w->phases._length, 1u);
  EXPECT_STREQ(w->phases._buffer[0].name, "cruise");
  ASSERT_EQ(w->phases._buffer[0].samples._length, 3u);
  const auto& last = w->phases._buffer[0].samples._buffer[2];
  EXPECT_DOUBLE_EQ(last.t, 2.0);
  EXPECT_DOUBLE_EQ(last.position[0], 20.0);
  EXPECT_DOUBLE_EQ(last.position[2], 99.0);
  EXPECT_DOUBLE_EQ(last.velocity[0], 10.0);
  ASSERT_EQ(last.controls._length, 2u);
  EXPECT_DOUBLE_EQ(last.controls._buffer[1], 6.0);
  EXPECT_EQ(nlohmann::json::parse(w->response_json), response);
}

TEST(ResultSample, ProblemBodyBecomesInputError) {
  nlohmann::json problem = {{"type", "/problems/out_of_range"},
                            {"status", 400},
                            {"code", "out_of_range"},
                            {"detail", "mission.rta_s must be > 0"}};
  ResultSample s("r-2", "VP-A", problem);
  EXPECT_EQ(s.get()->status_code, 1);
  EXPECT_STREQ(s.get()->message, "mission.rta_s must be > 0");
  EXPECT_EQ(s.get()->phases._length, 0u);
}

TEST(ResultSample, TruncatesLongIdentifiersSafely) {
  std::string long_id(200, 'a');
  ResultSample s(long_id, long_id, nlohmann::json{{"status", "ok"}});
  EXPECT_EQ(std::strlen(s.get()->request_id), 64u);
  EXPECT_EQ(std::strlen(s.get()->site_id), 64u);
}

}  // namespace
}  // namespace vertiplan::service::dds

namespace vertiplan::service::dds {
namespace {

TEST(ResultSample, NeverThrowsOnOddShapes) {
  for (const auto& j :
       {nlohmann::json(nullptr), nlohmann::json(3),
        nlohmann::json::array({1, 2}),
        nlohmann::json{
            {"status", 5},
            {"certificate", {{"passed", "yes"}}},
            {"report", "x"},
            {"trajectory", {{"phases", {{{"name", 7}, {"t", {1, "a"}}}}}}}}}) {
    ResultSample s("id", "site", j);
    EXPECT_EQ(s.get()->status_code, 6) << j.dump();
  }
}

}  // namespace
}  // namespace vertiplan::service::dds
