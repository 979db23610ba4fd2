#include "api/request_validation.h"

#include <gtest/gtest.h>

#include <functional>
#include <set>
#include <string>

#include "api/error_codes.h"
#include "api/mission_catalog.h"
#include "tests/api/mini_json_schema.h"
#include "tests/api/test_requests.h"

namespace vertiplan::api {
namespace {

using nlohmann::json;
using testing::BaseRequest;

struct Case {
  std::string name;
  std::function<void(json&)> mutate;
  std::string pointer;
  std::string code;
  // The JSON Schema can express this rule (false for calendar validity,
  // which JSON Schema's "format" only annotates).
  bool schema_rejects = true;
};

std::vector<Case> Cases() {
  const std::string s65(65, 'a');
  const std::string s129(129, 'a');
  return {
      {"not_an_object", [](json& r) { r = json::array(); }, "", "wrong_type"},
      {"string_document", [](json& r) { r = "plan"; }, "", "wrong_type"},
      {"site_id_missing", [](json& r) { r.erase("site_id"); }, "/site_id",
       "required"},
      {"site_id_null", [](json& r) { r["site_id"] = nullptr; }, "/site_id",
       "wrong_type"},
      {"site_id_empty", [](json& r) { r["site_id"] = ""; }, "/site_id",
       "out_of_range"},
      {"site_id_too_long", [s65](json& r) { r["site_id"] = s65; }, "/site_id",
       "out_of_range"},
      {"site_id_charset", [](json& r) { r["site_id"] = "EDDF/25R"; },
       "/site_id", "invalid_format"},
      {"vehicle_missing", [](json& r) { r.erase("vehicle"); }, "/vehicle",
       "required"},
      {"vehicle_array", [](json& r) { r["vehicle"] = json::array(); },
       "/vehicle", "wrong_type"},
      {"vehicle_too_long", [s65](json& r) { r["vehicle"] = s65; }, "/vehicle",
       "out_of_range"},
      {"vehicle_charset", [](json& r) { r["vehicle"] = "ehang 184"; },
       "/vehicle", "invalid_format"},
      {"request_id_number", [](json& r) { r["request_id"] = 7; }, "/request_id",
       "wrong_type"},
      {"request_id_empty", [](json& r) { r["request_id"] = ""; }, "/request_id",
       "out_of_range"},
      {"request_id_too_long", [s129](json& r) { r["request_id"] = s129; },
       "/request_id", "out_of_range"},
      {"request_id_charset", [](json& r) { r["request_id"] = "a b"; },
       "/request_id", "invalid_format"},
      {"request_id_non_ascii", [](json& r) { r["request_id"] = "caf\u00e9"; },
       "/request_id", "invalid_format"},
      {"mission_missing", [](json& r) { r.erase("mission"); }, "/mission",
       "required"},
      {"mission_string", [](json& r) { r["mission"] = "cruise_descent"; },
       "/mission", "wrong_type"},
      {"kind_missing", [](json& r) { r["mission"] = json::object(); },
       "/mission/kind", "required"},
      {"kind_number", [](json& r) { r["mission"]["kind"] = 1; },
       "/mission/kind", "wrong_type"},
      {"kind_empty", [](json& r) { r["mission"]["kind"] = ""; },
       "/mission/kind", "out_of_range"},
      {"kind_too_long", [s65](json& r) { r["mission"]["kind"] = s65; },
       "/mission/kind", "out_of_range"},
      {"kind_charset", [](json& r) { r["mission"]["kind"] = "Cruise-Descent"; },
       "/mission/kind", "invalid_format"},
      {"unknown_top_level", [](json& r) { r["colour"] = "red"; }, "/colour",
       "unknown_field"},
      {"unknown_escaped", [](json& r) { r["a/b~c"] = 1; }, "/a~1b~0c",
       "unknown_field"},
      {"solver_array", [](json& r) { r["solver"] = json::array(); }, "/solver",
       "wrong_type"},
      {"method_number", [](json& r) { r["solver"]["method"] = 3; },
       "/solver/method", "wrong_type"},
      {"method_unknown", [](json& r) { r["solver"]["method"] = "simplex"; },
       "/solver/method", "invalid_value"},
      {"max_iterations_zero",
       [](json& r) { r["solver"]["max_iterations"] = 0; },
       "/solver/max_iterations", "out_of_range"},
      {"max_iterations_huge",
       [](json& r) { r["solver"]["max_iterations"] = 100001; },
       "/solver/max_iterations", "out_of_range"},
      {"max_iterations_fraction",
       [](json& r) { r["solver"]["max_iterations"] = 2.5; },
       "/solver/max_iterations", "wrong_type"},
      {"max_iterations_string",
       [](json& r) { r["solver"]["max_iterations"] = "10"; },
       "/solver/max_iterations", "wrong_type"},
      {"tolerance_zero", [](json& r) { r["solver"]["tolerance"] = 0; },
       "/solver/tolerance", "out_of_range"},
      {"tolerance_above_one", [](json& r) { r["solver"]["tolerance"] = 2; },
       "/solver/tolerance", "out_of_range"},
      {"tolerance_string", [](json& r) { r["solver"]["tolerance"] = "1e-6"; },
       "/solver/tolerance", "wrong_type"},
      {"priority_negative", [](json& r) { r["priority"] = -1; }, "/priority",
       "out_of_range"},
      {"priority_above", [](json& r) { r["priority"] = 101; }, "/priority",
       "out_of_range"},
      {"priority_uint64_max",
       [](json& r) { r["priority"] = std::uint64_t{18446744073709551615u}; },
       "/priority", "out_of_range"},
      {"priority_fraction", [](json& r) { r["priority"] = 1.5; }, "/priority",
       "wrong_type"},
      {"priority_bool", [](json& r) { r["priority"] = true; }, "/priority",
       "wrong_type"},
      {"deadline_number", [](json& r) { r["deadline"] = 5; }, "/deadline",
       "wrong_type"},
      {"deadline_words", [](json& r) { r["deadline"] = "tomorrow"; },
       "/deadline", "invalid_format"},
      {"deadline_offset",
       [](json& r) { r["deadline"] = "2026-12-14T18:45:00+01:00"; },
       "/deadline", "invalid_format"},
      {"deadline_no_seconds",
       [](json& r) { r["deadline"] = "2026-12-14T18:45Z"; }, "/deadline",
       "invalid_format"},
      {"deadline_too_long",
       [](json& r) {
         r["deadline"] = "2026-12-14T18:45:00.00000000000000000000000Z";
       },
       "/deadline", "out_of_range"},
      {"deadline_feb_30",
       [](json& r) { r["deadline"] = "2026-02-30T00:00:00Z"; }, "/deadline",
       "invalid_format", /*schema_rejects=*/false},
      {"deadline_hour_25",
       [](json& r) { r["deadline"] = "2026-02-03T25:00:00Z"; }, "/deadline",
       "invalid_format", /*schema_rejects=*/false},
      {"timeout_zero", [](json& r) { r["timeout_ms"] = 0; }, "/timeout_ms",
       "out_of_range"},
      {"timeout_above_a_day", [](json& r) { r["timeout_ms"] = 86400001; },
       "/timeout_ms", "out_of_range"},
      {"timeout_string", [](json& r) { r["timeout_ms"] = "5000"; },
       "/timeout_ms", "wrong_type"},
      {"deadline_and_timeout",
       [](json& r) {
         r["deadline"] = "2026-12-14T18:45:00Z";
         r["timeout_ms"] = 5000;
       },
       "/timeout_ms", "mutually_exclusive"},
  };
}

class ApiValidationCase : public ::testing::TestWithParam<Case> {};

// Printed by gtest instead of the raw bytes of a Case.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

TEST_P(ApiValidationCase, ReportsExactlyThisViolation) {
  json built = BaseRequest();
  GetParam().mutate(built);
  // Parsed text has other number types (unsigned for non-negative
  // literals) than values built in C++; both must be judged alike.
  for (const json& r : {built, json::parse(built.dump())}) {
    ValidationErrors errors;
    ValidateEnvelope(r, &errors);
    ASSERT_EQ(errors.size(), 1u) << r.dump();
    EXPECT_EQ(errors[0].pointer, GetParam().pointer);
    EXPECT_EQ(errors[0].code, GetParam().code);
    EXPECT_NE(FindErrorCode(errors[0].code), nullptr);
    EXPECT_FALSE(errors[0].message.empty());
  }
}

TEST_P(ApiValidationCase, PointerResolvesOrNamesTheMissingMember) {
  json r = BaseRequest();
  GetParam().mutate(r);
  const json::json_pointer ptr(GetParam().pointer);
  if (GetParam().code == "required") {
    EXPECT_TRUE(r.contains(ptr.parent_pointer()));
    EXPECT_FALSE(r.contains(ptr));
  } else {
    EXPECT_TRUE(r.contains(ptr)) << GetParam().pointer;
  }
}

TEST_P(ApiValidationCase, SchemaAgrees) {
  testing::MiniSchema schema;
  schema.Add(testing::ReadJsonFile(
      testing::SourcePath("proto/json/v1/plan_request.schema.json")));
  json r = BaseRequest();
  GetParam().mutate(r);
  const auto violations = schema.Check("urn:vertiplan:json:v1:plan_request", r);
  for (const auto& v : violations) {
    EXPECT_EQ(v.find("unsupported"), std::string::npos) << v;
  }
  EXPECT_EQ(!violations.empty(), GetParam().schema_rejects) << r.dump();
}

INSTANTIATE_TEST_SUITE_P(All, ApiValidationCase, ::testing::ValuesIn(Cases()),
                         [](const auto& info) { return info.param.name; });

TEST(ApiValidation, AcceptsValidVariantsThatTheSchemaAcceptsToo) {
  testing::MiniSchema schema;
  schema.Add(testing::ReadJsonFile(
      testing::SourcePath("proto/json/v1/plan_request.schema.json")));
  const std::vector<std::function<void(json&)>> ok = {
      [](json&) {},
      [](json& r) { r["request_id"] = "3f2b8c1e-9d4a-4c7b-8e21-0a5f6d7c8b9e"; },
      [](json& r) { r["request_id"] = std::string(128, 'z'); },
      [](json& r) {
        r["solver"] = {{"method", "scp"}};
      },
      [](json& r) {
        r["solver"] = {{"method", "nlp"}, {"tolerance", 1}};
      },
      [](json& r) {
        r["solver"] = {{"method", "auto"}, {"max_iterations", 10.0}};
      },
      [](json& r) {
        r["solver"] = {{"trust_region", {{"radius", 2}}}};
      },
      [](json& r) { r["priority"] = 100; },
      [](json& r) { r["deadline"] = "2026-12-14T18:45:00Z"; },
      [](json& r) { r["deadline"] = "2026-12-14t18:45:00.123456z"; },
      [](json& r) { r["deadline"] = "2024-02-29T23:59:60Z"; },
      [](json& r) { r["timeout_ms"] = 86400000; },
      [](json& r) { r["mission"]["rta_s"] = 120; },
  };
  for (std::size_t i = 0; i < ok.size(); ++i) {
    json r = BaseRequest();
    ok[i](r);
    ValidationErrors errors;
    ValidateEnvelope(r, &errors);
    EXPECT_TRUE(errors.empty()) << r.dump() << ": " << errors[0].message;
    EXPECT_TRUE(schema.Check("urn:vertiplan:json:v1:plan_request", r).empty())
        << r.dump();
  }
}

TEST(ApiValidation, LongClientStringsAreEchoedShortAndValidUtf8) {
  json r = BaseRequest();
  std::string key = "a";  // so byte 64 falls inside a 2-byte character
  for (int i = 0; i < 100; ++i) key += "\u00e9";
  r[key] = 1;
  r["solver"] = {{"method", std::string(5000, 'q')}};
  ValidationErrors errors;
  ValidateEnvelope(r, &errors);
  ASSERT_EQ(errors.size(), 2u);
  for (const auto& e : errors) {
    EXPECT_LT(e.message.size(), 300u) << e.message;
    EXPECT_NO_THROW((void)json(e.message).dump()) << "invalid UTF-8";
  }
  EXPECT_EQ(errors[0].pointer, "/" + key);  // the pointer stays exact
}

TEST(ApiValidation, RequestIdRuleStandsAlone) {
  EXPECT_TRUE(IsValidRequestId("3f2b8c1e-9d4a-4c7b-8e21-0a5f6d7c8b9e"));
  EXPECT_TRUE(IsValidRequestId("job:42.a_b"));
  EXPECT_TRUE(IsValidRequestId(std::string(128, 'x')));
  EXPECT_FALSE(IsValidRequestId(std::string(129, 'x')));
  EXPECT_FALSE(IsValidRequestId(""));
  EXPECT_FALSE(IsValidRequestId("a b"));
  EXPECT_FALSE(IsValidRequestId("a/b"));
}

TEST(ApiValidation, ReportsEveryViolationNotJustTheFirst) {
  const json r = testing::ReadJsonFile(testing::SourcePath(
      "proto/json/v1/examples/invalid_envelope_many_violations.json"));
  ValidationErrors errors;
  ValidateEnvelope(r, &errors);
  std::set<std::pair<std::string, std::string>> got;
  for (const auto& e : errors) got.insert({e.pointer, e.code});
  const std::set<std::pair<std::string, std::string>> want = {
      {"/request_id", "invalid_format"},
      {"/site_id", "required"},
      {"/vehicle", "wrong_type"},
      {"/solver/method", "invalid_value"},
      {"/solver/max_iterations", "out_of_range"},
      {"/solver/tolerance", "out_of_range"},
      {"/priority", "wrong_type"},
      {"/deadline", "invalid_format"},
      {"/colour", "unknown_field"},
  };
  EXPECT_EQ(got, want);
  EXPECT_EQ(errors.size(), want.size());
}

// Test doubles: a catalog holding one fake mission kind, never registered in
// the product.
class FakeHover final : public MissionHandler {
 public:
  std::string_view kind() const override { return "fake_hover"; }
  json Describe() const override { return json::object(); }
  void Validate(const json& request, ValidationErrors* errors) const override {
    if (!request["mission"].contains("altitude_m")) {
      errors->push_back({"/mission/altitude_m", "required", "required"});
    }
  }
  PlanResponse Solve(const PlanRequest&, const SolveControl&) const override {
    return {};
  }
};

class OneKindCatalog final : public MissionCatalog {
 public:
  const MissionHandler* Find(std::string_view kind) const override {
    return kind == hover_.kind() ? &hover_ : nullptr;
  }
  std::vector<const MissionHandler*> All() const override { return {&hover_}; }

 private:
  FakeHover hover_;
};

class EmptyCatalog final : public MissionCatalog {
 public:
  const MissionHandler* Find(std::string_view) const override {
    return nullptr;
  }
  std::vector<const MissionHandler*> All() const override { return {}; }
};

TEST(ApiValidation, UnknownKindListsTheKnownKinds) {
  json r = BaseRequest();
  r["mission"]["kind"] = "teleport";
  ValidationErrors errors;
  ValidatePlanRequest(r, &errors, OneKindCatalog());
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].pointer, "/mission/kind");
  EXPECT_EQ(errors[0].code, "unknown_mission_kind");
  EXPECT_NE(errors[0].message.find("teleport"), std::string::npos);
  EXPECT_NE(errors[0].message.find("fake_hover"), std::string::npos);

  errors.clear();
  ValidatePlanRequest(r, &errors, EmptyCatalog());
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message.find("none in this build"), std::string::npos);
}

TEST(ApiValidation, DocumentedKindWithoutHandlerIsNotImplemented) {
  ValidationErrors errors;
  ValidatePlanRequest(BaseRequest(), &errors, EmptyCatalog());
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].pointer, "/mission/kind");
  EXPECT_EQ(errors[0].code, "not_implemented");
}

TEST(ApiValidation, MissionParametersAreDelegatedAndJoinEnvelopeErrors) {
  json r = BaseRequest();
  r["mission"]["kind"] = "fake_hover";
  r["priority"] = -5;
  ValidationErrors errors;
  ValidatePlanRequest(r, &errors, OneKindCatalog());
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].pointer, "/priority");
  EXPECT_EQ(errors[1].pointer, "/mission/altitude_m");

  r.erase("priority");
  r["mission"]["altitude_m"] = 30;
  errors.clear();
  ValidatePlanRequest(r, &errors, OneKindCatalog());
  EXPECT_TRUE(errors.empty());
}

TEST(ApiValidation, MalformedKindIsNotLookedUp) {
  json r = BaseRequest();
  r["mission"]["kind"] = "Fake_Hover";
  ValidationErrors errors;
  ValidatePlanRequest(r, &errors, OneKindCatalog());
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].code, "invalid_format");
}

TEST(ApiValidation, BuiltinHandlersHaveWellFormedKinds) {
  for (const MissionHandler* h : BuiltinMissions().All()) {
    json r = BaseRequest();
    r["mission"]["kind"] = std::string(h->kind());
    ValidationErrors errors;
    ValidateEnvelope(r, &errors);
    EXPECT_TRUE(errors.empty()) << h->kind();
    EXPECT_TRUE(h->Describe().is_object()) << h->kind();
    EXPECT_EQ(BuiltinMissions().Find(h->kind()), h);
  }
}

}  // namespace
}  // namespace vertiplan::api
