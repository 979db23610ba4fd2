#include "api/plan_codec.h"

#include <gtest/gtest.h>

#include <chrono>
#include <set>

#include "api/request_deadline.h"
#include "api/rfc3339.h"
#include "api/uuid.h"
#include "tests/api/mini_json_schema.h"
#include "tests/api/test_requests.h"

namespace vertiplan::api {
namespace {

using nlohmann::json;

TEST(ApiCodec, MethodNamesRoundTrip) {
  for (Method m : {Method::kAuto, Method::kScp, Method::kNlp}) {
    Method back{};
    ASSERT_TRUE(FromString(ToString(m), &back)) << ToString(m);
    EXPECT_EQ(back, m);
  }
  EXPECT_EQ(ToString(Method::kScp), "scp");
  Method m = Method::kNlp;
  EXPECT_FALSE(FromString("SCP", &m));
  EXPECT_EQ(m, Method::kNlp);  // untouched on failure
}

TEST(ApiCodec, StatusNamesRoundTripAndAreDistinct) {
  std::set<std::string_view> names;
  for (PlanStatus s : {PlanStatus::kOk, PlanStatus::kNotConverged,
                       PlanStatus::kDeadline, PlanStatus::kCancelled,
                       PlanStatus::kNoSolution, PlanStatus::kInvalidInput,
                       PlanStatus::kNotImplemented, PlanStatus::kInternal}) {
    PlanStatus back{};
    ASSERT_TRUE(FromString(ToString(s), &back));
    EXPECT_EQ(back, s);
    EXPECT_TRUE(names.insert(ToString(s)).second);
  }
  EXPECT_EQ(ToString(PlanStatus::kNotConverged), "not_converged");
  PlanStatus s{};
  EXPECT_FALSE(FromString("succeeded", &s));
}

TEST(ApiCodec, StatusPredicates) {
  EXPECT_TRUE(IsOk(PlanStatus::kOk));
  EXPECT_FALSE(IsOk(PlanStatus::kNotConverged));
  EXPECT_TRUE(CarriesIterate(PlanStatus::kDeadline));
  EXPECT_TRUE(CarriesIterate(PlanStatus::kNotConverged));
  EXPECT_FALSE(CarriesIterate(PlanStatus::kNoSolution));
  EXPECT_FALSE(CarriesIterate(PlanStatus::kCancelled));
  EXPECT_TRUE(IsRequestError(PlanStatus::kInvalidInput));
  EXPECT_TRUE(IsRequestError(PlanStatus::kNotImplemented));
  EXPECT_FALSE(IsRequestError(PlanStatus::kInternal));
}

TEST(ApiCodec, DecodesEveryEnvelopeMember) {
  const json j = {
      {"request_id", "req-1"},
      {"site_id", "EDDF-25R"},
      {"vehicle", "ehang184"},
      {"mission", {{"kind", "cruise_descent"}, {"rta_s", 120}}},
      {"solver",
       {{"method", "nlp"},
        {"max_iterations", 40},
        {"tolerance", 1e-6},
        {"mesh_points", 50}}},
      {"priority", 7},
      {"timeout_ms", 2500},
  };
  ValidationErrors errors;
  const auto r = DecodePlanRequest(j, &errors);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(r->request_id, "req-1");
  EXPECT_EQ(r->site_id, "EDDF-25R");
  EXPECT_EQ(r->vehicle, "ehang184");
  EXPECT_EQ(r->mission_kind, "cruise_descent");
  EXPECT_EQ(r->mission["rta_s"], 120);
  EXPECT_EQ(r->solver.method, Method::kNlp);
  EXPECT_EQ(r->solver.max_iterations, 40);
  EXPECT_EQ(r->solver.tolerance, 1e-6);
  EXPECT_EQ(r->solver.extra, json({{"mesh_points", 50}}));
  EXPECT_EQ(r->priority, 7);
  EXPECT_FALSE(r->deadline.has_value());
  EXPECT_EQ(r->timeout_ms, 2500);
}

TEST(ApiCodec, DefaultsWhenOptionalMembersAreAbsent) {
  ValidationErrors errors;
  const auto r = DecodePlanRequest(testing::BaseRequest(), &errors);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(IsCanonicalUuid(r->request_id)) << r->request_id;
  EXPECT_EQ(r->solver.method, Method::kAuto);
  EXPECT_FALSE(r->solver.max_iterations.has_value());
  EXPECT_FALSE(r->solver.tolerance.has_value());
  EXPECT_EQ(r->priority, 0);
  EXPECT_FALSE(r->timeout_ms.has_value());
  const auto again = DecodePlanRequest(testing::BaseRequest(), &errors);
  EXPECT_NE(r->request_id, again->request_id);
}

TEST(ApiCodec, DecodeRefusesAnInvalidEnvelope) {
  json j = testing::BaseRequest();
  j["priority"] = "high";
  ValidationErrors errors;
  EXPECT_FALSE(DecodePlanRequest(j, &errors).has_value());
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].pointer, "/priority");
}

TEST(ApiCodec, RequestRoundTripsThroughJson) {
  PlanRequest r;
  r.request_id = "abc:1";
  r.site_id = "vp-1";
  r.vehicle = "tiltwing";
  r.mission_kind = "vtol_takeoff";
  r.mission = {{"kind", "vtol_takeoff"}, {"hover_m", 15.5}};
  r.solver.method = Method::kScp;
  r.solver.max_iterations = 12;
  r.solver.tolerance = 0.001;
  r.solver.extra = {{"trust_region", "adaptive"}};
  r.priority = 3;
  r.deadline = "2026-12-14T18:45:00Z";
  const json j = EncodePlanRequest(r);
  ValidationErrors errors;
  const auto back = DecodePlanRequest(j, &errors);
  ASSERT_TRUE(back.has_value()) << errors[0].message;
  EXPECT_EQ(EncodePlanRequest(*back), j);
  EXPECT_EQ(back->solver.extra, r.solver.extra);
  EXPECT_EQ(back->deadline, r.deadline);
  EXPECT_EQ(back->mission, r.mission);
}

TEST(ApiCodec, ResponseRoundTripsAndMatchesItsSchema) {
  PlanResponse r;
  r.request_id = "req-9";
  r.status = PlanStatus::kNotConverged;
  r.message = "iteration limit";
  r.trajectory = {{"phases", json::array({{{"name", "cruise"},
                                           {"t", {0.0, 1.0}},
                                           {"x", {{0, 1}, {2, 3}}}}})}};
  r.report = {{"iterations", 30}};
  r.certificate = {{"passed", false}, {"max_violation", 0.2}};
  r.warm_start = {{"entry", "k1"}};
  const json j = EncodePlanResponse(r);
  EXPECT_FALSE(j.contains("error"));
  testing::MiniSchema schema;
  schema.Add(testing::ReadJsonFile(
      testing::SourcePath("proto/json/v1/problem.schema.json")));
  schema.Add(testing::ReadJsonFile(
      testing::SourcePath("proto/json/v1/plan_response.schema.json")));
  EXPECT_TRUE(schema.Check("urn:vertiplan:json:v1:plan_response", j).empty());

  std::string error;
  const auto back = DecodePlanResponse(j, &error);
  ASSERT_TRUE(back.has_value()) << error;
  EXPECT_EQ(EncodePlanResponse(*back), j);
  EXPECT_EQ(back->status, PlanStatus::kNotConverged);

  json broken = j;
  broken["certificate"].erase("passed");
  EXPECT_FALSE(DecodePlanResponse(broken, &error).has_value());
  EXPECT_NE(error.find("certificate"), std::string::npos);
  EXPECT_FALSE(
      schema.Check("urn:vertiplan:json:v1:plan_response", broken).empty());
  broken = j;
  broken["status"] = "succeeded";
  EXPECT_FALSE(DecodePlanResponse(broken, &error).has_value());
}

TEST(ApiCodec, DefaultResponseSaysNoSolveRan) {
  const json j = EncodePlanResponse(PlanResponse{});
  EXPECT_EQ(j["status"], "internal");
  EXPECT_EQ(j["certificate"]["passed"], false);
  EXPECT_TRUE(j["warm_start"].is_null());
}

TEST(ApiUuid, GeneratesDistinctVersion4Ids) {
  std::set<std::string> ids;
  for (int i = 0; i < 2000; ++i) {
    const std::string id = GenerateUuidV4();
    ASSERT_TRUE(IsCanonicalUuid(id)) << id;
    EXPECT_EQ(id[14], '4') << id;  // version
    EXPECT_NE(std::string("89ab").find(id[19]), std::string::npos) << id;
    ids.insert(id);
  }
  EXPECT_EQ(ids.size(), 2000u);
  EXPECT_FALSE(IsCanonicalUuid("3f2b8c1e9d4a4c7b8e210a5f6d7c8b9e"));
  EXPECT_FALSE(IsCanonicalUuid("3f2b8c1e-9d4a-4c7b-8e21-0a5f6d7c8b9g"));
}

TEST(ApiRfc3339, ParsesUtcTimestampsToTheRightInstant) {
  using namespace std::chrono;
  EXPECT_EQ(ParseRfc3339Utc("1970-01-01T00:00:00Z"),
            system_clock::time_point{});
  const auto t = ParseRfc3339Utc("2026-12-14T18:45:00.5Z");
  ASSERT_TRUE(t.has_value());
  const auto want = sys_days{year{2026} / 12 / 14} + hours{18} + minutes{45} +
                    milliseconds{500};
  EXPECT_EQ(*t, time_point_cast<system_clock::duration>(want));
  // 1 Jan 2000 is 946684800 s after the epoch (a published constant).
  EXPECT_EQ(duration_cast<seconds>(
                ParseRfc3339Utc("2000-01-01T00:00:00Z")->time_since_epoch())
                .count(),
            946684800);
  EXPECT_EQ(FormatRfc3339Utc(*t), "2026-12-14T18:45:00.500Z");
  EXPECT_EQ(ParseRfc3339Utc(FormatRfc3339Utc(*t)), t);
  for (const char* bad :
       {"", "2026-12-14", "2026-12-14T18:45:00", "2026-12-14T18:45:00+00:00",
        "2026-13-01T00:00:00Z", "2026-12-14T18:45:00.Z", "2026-12-14 18:45:00Z",
        "2026-12-14T18:45:00Zjunk"}) {
    EXPECT_FALSE(ParseRfc3339Utc(bad).has_value()) << bad;
  }
}

TEST(ApiRequestDeadline, TimeoutCountsFromTheGivenInstant) {
  using namespace std::chrono;
  PlanRequest r;
  const auto now_sys = system_clock::now();
  const auto now = steady_clock::now();
  EXPECT_FALSE(RequestDeadline(r, now_sys, now).has_value());
  r.timeout_ms = 1500;
  EXPECT_EQ(RequestDeadline(r, now_sys, now), now + milliseconds(1500));
  r.timeout_ms.reset();
  r.deadline = FormatRfc3339Utc(now_sys + seconds(30));
  const auto d = RequestDeadline(r, now_sys, now);
  ASSERT_TRUE(d.has_value());
  // Formatting truncates to milliseconds.
  EXPECT_LE(*d - now, seconds(30));
  EXPECT_GT(*d - now, seconds(30) - milliseconds(1));
}

}  // namespace
}  // namespace vertiplan::api
