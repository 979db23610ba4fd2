#include "api/problem_details.h"

#include <gtest/gtest.h>

#include "api/error_codes.h"
#include "tests/api/mini_json_schema.h"
#include "tests/api/test_requests.h"

namespace vertiplan::api {
namespace {

using nlohmann::json;

testing::MiniSchema ProblemSchema() {
  testing::MiniSchema s;
  s.Add(testing::ReadJsonFile(
      testing::SourcePath("proto/json/v1/problem.schema.json")));
  return s;
}

TEST(ApiProblem, CarriesRegistryTitleStatusAndTypeUri) {
  const ProblemDetails p =
      MakeProblem(codes::kQueueFull, "queue at 64 jobs", "req-1", "/v1/plans");
  const json j = p.ToJson();
  EXPECT_EQ(j["type"], "/problems/queue_full");
  EXPECT_EQ(j["title"], "Queue full");
  EXPECT_EQ(j["status"], 503);
  EXPECT_EQ(j["code"], "queue_full");
  EXPECT_EQ(j["detail"], "queue at 64 jobs");
  EXPECT_EQ(j["instance"], "/v1/plans");
  EXPECT_EQ(j["request_id"], "req-1");
  EXPECT_FALSE(j.contains("errors"));
  EXPECT_TRUE(
      ProblemSchema().Check("urn:vertiplan:json:v1:problem", j).empty());
}

TEST(ApiProblem, EmptyOptionalMembersAreOmitted) {
  const json j = MakeProblem(codes::kInternal, "").ToJson();
  EXPECT_EQ(j.size(), 4u) << j.dump();  // type, title, status, code
  EXPECT_TRUE(
      ProblemSchema().Check("urn:vertiplan:json:v1:problem", j).empty());
}

TEST(ApiProblem, EveryRegistryCodeGivesASchemaValidProblem) {
  const auto schema = ProblemSchema();
  for (const auto& e : AllErrorCodes()) {
    const json j = MakeProblem(e.code, "d", "r").ToJson();
    EXPECT_EQ(j["status"], e.http_status);
    EXPECT_EQ(j["type"], "/problems/" + std::string(e.code));
    EXPECT_TRUE(schema.Check("urn:vertiplan:json:v1:problem", j).empty())
        << e.code;
  }
}

TEST(ApiProblem, UnregisteredCodeBecomesInternal) {
  const ProblemDetails p = MakeProblem("made_up", "boom");
  EXPECT_EQ(p.code, "internal");
  EXPECT_EQ(p.status, 500);
  EXPECT_NE(p.detail.find("made_up"), std::string::npos);
}

TEST(ApiProblem, ValidationProblemListsErrorsWithPointerCodeDetail) {
  const ValidationErrors errors = {
      {"/priority", "out_of_range", "must be in [0, 100] (got -1)"},
      {"/mission/kind", "required", "required"},
  };
  const json j = MakeValidationProblem(errors, "req-2").ToJson();
  EXPECT_EQ(j["code"], "invalid_request");
  EXPECT_EQ(j["status"], 400);
  ASSERT_EQ(j["errors"].size(), 2u);
  EXPECT_EQ(j["errors"][0], json({{"pointer", "/priority"},
                                  {"code", "out_of_range"},
                                  {"detail", "must be in [0, 100] (got -1)"}}));
  EXPECT_EQ(j["errors"][1]["pointer"], "/mission/kind");
  EXPECT_EQ(j["request_id"], "req-2");
  EXPECT_TRUE(
      ProblemSchema().Check("urn:vertiplan:json:v1:problem", j).empty());
}

TEST(ApiProblem, ValidationProblemTakesTheCodeAllErrorsShare) {
  const json single = MakeValidationProblem(
                          {{"/mission/rta_s", "infeasible_input", "too short"}})
                          .ToJson();
  EXPECT_EQ(single["code"], "infeasible_input");
  EXPECT_EQ(single["status"], 422);
  EXPECT_EQ(single["detail"], "/mission/rta_s: too short");
  const json big = MakeValidationProblem({{"", "too_large", "2 MiB"}}).ToJson();
  EXPECT_EQ(big["status"], 413);
  EXPECT_EQ(big["detail"], "2 MiB");
  const json ni =
      MakeValidationProblem({{"/mission/kind", "not_implemented", "x"}})
          .ToJson();
  EXPECT_EQ(ni["status"], 501);
  const json mixed = MakeValidationProblem({{"/a", "infeasible_input", "x"},
                                            {"/b", "out_of_range", "y"}})
                         .ToJson();
  EXPECT_EQ(mixed["code"], "invalid_request");
  EXPECT_EQ(mixed["status"], 400);
}

TEST(ApiProblem, ErrorListIsCappedAndSaysHowManyWereOmitted) {
  ValidationErrors many;
  for (int i = 0; i < 250; ++i) {
    many.push_back({"/k" + std::to_string(i), "unknown_field", "unknown"});
  }
  const json j = MakeValidationProblem(many).ToJson();
  EXPECT_EQ(j["errors"].size(), kMaxProblemErrors);
  EXPECT_EQ(j["errors_omitted"], 250 - kMaxProblemErrors);
  EXPECT_EQ(j["errors"][0]["pointer"], "/k0");
  EXPECT_NE(j["detail"].get<std::string>().find("250"), std::string::npos);
}

TEST(ApiProblem, ExtensionsCannotOverrideCoreMembers) {
  ProblemDetails p = MakeProblem(codes::kQueueFull, "full");
  p.extensions = {{"retry_after_s", 2}, {"status", 200}, {"code", "ok"}};
  const json j = p.ToJson();
  EXPECT_EQ(j["retry_after_s"], 2);
  EXPECT_EQ(j["status"], 503);
  EXPECT_EQ(j["code"], "queue_full");
}

TEST(ApiProblem, ParsesBackWhatItWrites) {
  ProblemDetails p = MakeValidationProblem(
      {{"/x", "wrong_type", "must be a string"}}, "id-1", "/v1/plans/id-1");
  p.extensions = {{"retry_after_s", 1}};
  const auto back = ProblemFromJson(p.ToJson());
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->ToJson(), p.ToJson());
  EXPECT_FALSE(ProblemFromJson(json{{"title", "x"}}).has_value());
}

}  // namespace
}  // namespace vertiplan::api
