#include "api/run_plan.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>

#include "api/request_parsing.h"
#include "api/request_validation.h"
#include "api/uuid.h"
#include "tests/api/mini_json_schema.h"
#include "tests/api/test_requests.h"

namespace vertiplan::api {
namespace {

using nlohmann::json;

testing::MiniSchema ResponseSchema() {
  testing::MiniSchema s;
  s.Add(testing::ReadJsonFile(
      testing::SourcePath("proto/json/v1/problem.schema.json")));
  s.Add(testing::ReadJsonFile(
      testing::SourcePath("proto/json/v1/plan_response.schema.json")));
  return s;
}

void ExpectSchemaValid(const json& response) {
  const auto v =
      ResponseSchema().Check("urn:vertiplan:json:v1:plan_response", response);
  EXPECT_TRUE(v.empty()) << response.dump(2) << "\nfirst: " << v.front();
}

// Test double: what a mission handler might do, driven by the test.
class FakeHandler final : public MissionHandler {
 public:
  enum class Mode { kOk, kThrow, kThrowInValidate, kNoPassed, kWrongId };
  Mode mode = Mode::kOk;
  mutable int solves = 0;
  mutable PlanRequest seen;
  mutable SolveControl seen_control;

  std::string_view kind() const override { return "fake_kind"; }
  json Describe() const override { return json::object(); }
  void Validate(const json&, ValidationErrors*) const override {
    if (mode == Mode::kThrowInValidate) throw std::logic_error("bad rule");
  }
  PlanResponse Solve(const PlanRequest& r,
                     const SolveControl& c) const override {
    ++solves;
    seen = r;
    seen_control = c;
    if (mode == Mode::kThrow) throw std::runtime_error("solver exploded");
    PlanResponse out;
    out.request_id = mode == Mode::kWrongId ? "other" : r.request_id;
    out.status = PlanStatus::kOk;
    out.message = "converged";
    out.trajectory = {{"phases", json::array({{{"t", {0.0, 1.0}}}})}};
    out.certificate = mode == Mode::kNoPassed ? json{{"checked", true}}
                                              : json{{"passed", true}};
    return out;
  }
};

class FakeCatalog final : public MissionCatalog {
 public:
  explicit FakeCatalog(const FakeHandler* h) : h_(h) {}
  const MissionHandler* Find(std::string_view kind) const override {
    return kind == h_->kind() ? h_ : nullptr;
  }
  std::vector<const MissionHandler*> All() const override { return {h_}; }

 private:
  const FakeHandler* h_;
};

json FakeRequest() {
  json r = testing::BaseRequest();
  r["request_id"] = "req-fake";
  r["mission"]["kind"] = "fake_kind";
  return r;
}

TEST(ApiRunPlan, UnknownKindFailsWithItsCodeAndPointer) {
  json r = testing::BaseRequest();
  r["request_id"] = "req-1";
  r["mission"]["kind"] = "teleport";
  const json out = RunPlan(r, {});
  EXPECT_EQ(out["status"], "invalid_input");
  EXPECT_EQ(out["request_id"], "req-1");
  EXPECT_EQ(out["error"]["code"], "unknown_mission_kind");
  EXPECT_EQ(out["error"]["status"], 400);
  EXPECT_EQ(out["error"]["request_id"], "req-1");
  ASSERT_EQ(out["error"]["errors"].size(), 1u);
  EXPECT_EQ(out["error"]["errors"][0]["pointer"], "/mission/kind");
  EXPECT_EQ(out["certificate"]["passed"], false);
  EXPECT_TRUE(out["trajectory"].empty());
  ExpectSchemaValid(out);
}

TEST(ApiRunPlan, DocumentedKindWithoutHandlerIsNotImplementedNeverSolved) {
  FakeHandler h;
  const json out = RunPlan(testing::BaseRequest(), {}, FakeCatalog(&h));
  EXPECT_EQ(out["status"], "not_implemented");
  EXPECT_EQ(out["error"]["code"], "not_implemented");
  EXPECT_EQ(out["error"]["status"], 501);
  EXPECT_TRUE(IsCanonicalUuid(out["request_id"].get<std::string>()));
  EXPECT_EQ(h.solves, 0);
  ExpectSchemaValid(out);
}

TEST(ApiRunPlan, BuiltinCatalogFailsEveryDocumentedKindHonestly) {
  for (const char* kind :
       {"cruise_descent", "runway_landing", "vtol_takeoff", "vtol_landing"}) {
    json r = testing::BaseRequest();
    r["mission"]["kind"] = kind;
    const json out = RunPlan(r, {});
    if (BuiltinMissions().Find(kind) != nullptr) {
      // A handler exists: the kind is looked up, never refused as unknown.
      EXPECT_NE(out["status"], "not_implemented") << kind;
      continue;
    }
    EXPECT_EQ(out["status"], "not_implemented") << kind;
    EXPECT_EQ(out["certificate"]["passed"], false) << kind;
  }
}

TEST(ApiRunPlan, InvalidRequestIdIsReplacedByAGeneratedOne) {
  json r = testing::BaseRequest();
  r["request_id"] = "bad id with spaces";
  const json out = RunPlan(r, {});
  EXPECT_TRUE(IsCanonicalUuid(out["request_id"].get<std::string>()));
  EXPECT_EQ(out["error"]["request_id"], out["request_id"]);
}

TEST(ApiRunPlan, BodyErrorsBecomeProblems) {
  const json malformed = RunPlanBody("{\"site_id\": ", {});
  EXPECT_EQ(malformed["status"], "invalid_input");
  EXPECT_EQ(malformed["error"]["code"], "malformed_json");
  EXPECT_EQ(malformed["error"]["errors"][0]["pointer"], "");
  ExpectSchemaValid(malformed);

  RequestLimits tiny;
  tiny.max_body_bytes = 10;
  const json big = RunPlanBody(testing::BaseRequest().dump(), {}, tiny);
  EXPECT_EQ(big["error"]["code"], "too_large");
  EXPECT_EQ(big["error"]["status"], 413);

  const json empty = RunPlanBody("", {});
  EXPECT_EQ(empty["error"]["code"], "malformed_json");
}

TEST(ApiRunPlan, PassesTheDecodedRequestToTheHandlerAndEncodesItsResult) {
  FakeHandler h;
  json r = FakeRequest();
  r["solver"] = {{"method", "scp"}, {"max_iterations", 9}};
  const json out = RunPlan(r, {}, FakeCatalog(&h));
  EXPECT_EQ(h.solves, 1);
  EXPECT_EQ(h.seen.request_id, "req-fake");
  EXPECT_EQ(h.seen.mission_kind, "fake_kind");
  EXPECT_EQ(h.seen.solver.method, Method::kScp);
  EXPECT_EQ(h.seen.solver.max_iterations, 9);
  EXPECT_FALSE(h.seen_control.deadline.has_value());
  EXPECT_EQ(out["status"], "ok");
  EXPECT_EQ(out["request_id"], "req-fake");
  EXPECT_EQ(out["certificate"]["passed"], true);
  EXPECT_FALSE(out.contains("error"));
  ExpectSchemaValid(out);
}

TEST(ApiRunPlan, HandlerExceptionBecomesInternal) {
  FakeHandler h;
  h.mode = FakeHandler::Mode::kThrow;
  const json out = RunPlan(FakeRequest(), {}, FakeCatalog(&h));
  EXPECT_EQ(out["status"], "internal");
  EXPECT_EQ(out["request_id"], "req-fake");
  EXPECT_EQ(out["error"]["code"], "internal");
  EXPECT_NE(out["message"].get<std::string>().find("solver exploded"),
            std::string::npos);
  ExpectSchemaValid(out);
}

TEST(ApiRunPlan, HandlerValidationExceptionBecomesInternalNotAThrow) {
  FakeHandler h;
  h.mode = FakeHandler::Mode::kThrowInValidate;
  ValidationErrors errors;
  EXPECT_NO_THROW(ValidatePlanRequest(FakeRequest(), &errors, FakeCatalog(&h)));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].pointer, "/mission");
  EXPECT_EQ(errors[0].code, "internal");
  const json out = RunPlan(FakeRequest(), {}, FakeCatalog(&h));
  EXPECT_EQ(out["status"], "internal");
  EXPECT_EQ(out["error"]["status"], 500);
  EXPECT_EQ(h.solves, 0);
}

TEST(ApiRunPlan, MalformedHandlerResultsBecomeInternal) {
  FakeHandler h;
  h.mode = FakeHandler::Mode::kNoPassed;
  EXPECT_EQ(RunPlan(FakeRequest(), {}, FakeCatalog(&h))["status"], "internal");
  h.mode = FakeHandler::Mode::kWrongId;
  EXPECT_EQ(RunPlan(FakeRequest(), {}, FakeCatalog(&h))["status"], "internal");
}

TEST(ApiRunPlan, PastDeadlineIsNotSolved) {
  FakeHandler h;
  json r = FakeRequest();
  r["deadline"] = "2000-01-01T00:00:00Z";
  const json out = RunPlan(r, {}, FakeCatalog(&h));
  EXPECT_EQ(out["status"], "deadline");
  EXPECT_EQ(out["error"]["code"], "deadline_passed");
  EXPECT_EQ(h.solves, 0);
  ExpectSchemaValid(out);
}

TEST(ApiRunPlan, TimeoutTightensButNeverLoosensTheCallersDeadline) {
  using namespace std::chrono;
  FakeHandler h;
  json r = FakeRequest();
  r["timeout_ms"] = 60000;
  const auto before = steady_clock::now();
  RunPlan(r, {}, FakeCatalog(&h));
  ASSERT_TRUE(h.seen_control.deadline.has_value());
  EXPECT_GE(*h.seen_control.deadline, before + milliseconds(60000));
  EXPECT_LE(*h.seen_control.deadline,
            steady_clock::now() + milliseconds(60000));

  SolveControl c;
  c.deadline = steady_clock::now() + seconds(5);
  RunPlan(r, c, FakeCatalog(&h));
  EXPECT_EQ(h.seen_control.deadline, c.deadline);
}

TEST(ApiRunPlan, CancelledBeforeStartIsNotSolved) {
  FakeHandler h;
  SolveControl c;
  c.should_cancel = [] { return true; };
  const json out = RunPlan(FakeRequest(), c, FakeCatalog(&h));
  EXPECT_EQ(out["status"], "cancelled");
  EXPECT_EQ(h.solves, 0);
  ExpectSchemaValid(out);
}

}  // namespace
}  // namespace vertiplan::api

namespace vertiplan::api {
namespace {

TEST(ApiRequestParsing, RefusesDeepNestingAsTooLarge) {
  RequestLimits limits;
  limits.max_depth = 4;
  ValidationErrors errors;
  EXPECT_TRUE(ParseRequestBody("{\"a\":[[[1]]]}", limits, &errors));
  EXPECT_TRUE(errors.empty());
  EXPECT_FALSE(ParseRequestBody("{\"a\":[[[[1]]]]}", limits, &errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].code, "too_large");
  EXPECT_NE(errors[0].message.find("4"), std::string::npos);

  // 400000 levels with the default limit: refused, not a stack overflow.
  const std::string deep = std::string(400000, '[') + std::string(400000, ']');
  errors.clear();
  EXPECT_FALSE(ParseRequestBody(deep, RequestLimits{}, &errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].code, "too_large");
}

TEST(ApiRequestParsing, LimitsValidateNamesTheField) {
  RequestLimits l;
  EXPECT_EQ(l.Validate(), "");
  l.max_depth = 0;
  EXPECT_NE(l.Validate().find("max_depth"), std::string::npos);
  l = RequestLimits{};
  l.max_body_bytes = 0;
  EXPECT_NE(l.Validate().find("max_body_bytes"), std::string::npos);
}

TEST(ApiMissions, DescribeListsHandlersAndDocumentedKinds) {
  FakeHandler h;
  const json d = DescribeMissions(FakeCatalog(&h));
  ASSERT_EQ(d["missions"].size(), 1u);
  EXPECT_EQ(d["missions"][0]["kind"], "fake_kind");
  EXPECT_TRUE(d["missions"][0]["parameters"].is_object());
  EXPECT_EQ(d["documented_kinds"], json({"cruise_descent", "runway_landing",
                                         "vtol_takeoff", "vtol_landing"}));
  EXPECT_EQ(DescribeMissions(BuiltinMissions())["missions"].size(),
            BuiltinMissions().All().size());
}

}  // namespace
}  // namespace vertiplan::api
