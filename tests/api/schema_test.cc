// The JSON Schema files parse, agree with api/request_limits.h, and every
// example request under proto/json/v1/examples/ is judged the same way by
// the schema and by the C++ validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "api/plan_codec.h"
#include "api/request_limits.h"
#include "api/request_validation.h"
#include "tests/api/mini_json_schema.h"
#include "tests/api/test_requests.h"

namespace vertiplan::api {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kDir = testing::SourcePath("proto/json/v1");

json Schema(const std::string& name) {
  return testing::ReadJsonFile(kDir + "/" + name);
}

testing::MiniSchema AllSchemas() {
  testing::MiniSchema s;
  for (const char* f : {"plan_request.schema.json", "plan_response.schema.json",
                        "problem.schema.json"}) {
    s.Add(Schema(f));
  }
  return s;
}

std::vector<fs::path> Examples() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kDir + "/examples")) {
    if (e.path().extension() == ".json") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool IsResponse(const json& j) {
  return j.is_object() && j.contains("status") && j.contains("certificate");
}

TEST(ApiSchema, FilesParseAndDeclareDraft202012) {
  for (const char* f : {"plan_request.schema.json", "plan_response.schema.json",
                        "problem.schema.json"}) {
    const json s = Schema(f);
    EXPECT_EQ(s["$schema"], "https://json-schema.org/draft/2020-12/schema")
        << f;
    EXPECT_TRUE(s["$id"].is_string()) << f;
    EXPECT_EQ(s["type"], "object") << f;
  }
}

TEST(ApiSchema, RequestBoundsMatchTheValidationLimits) {
  const json p = Schema("plan_request.schema.json")["properties"];
  EXPECT_EQ(p["request_id"]["maxLength"], limits::kMaxRequestIdLength);
  EXPECT_EQ(p["site_id"]["maxLength"], limits::kMaxSiteIdLength);
  EXPECT_EQ(p["vehicle"]["maxLength"], limits::kMaxVehicleLength);
  EXPECT_EQ(p["mission"]["properties"]["kind"]["maxLength"],
            limits::kMaxMissionKindLength);
  EXPECT_EQ(p["deadline"]["maxLength"], limits::kMaxDeadlineLength);
  EXPECT_EQ(p["priority"]["minimum"], limits::kMinPriority);
  EXPECT_EQ(p["priority"]["maximum"], limits::kMaxPriority);
  EXPECT_EQ(p["timeout_ms"]["minimum"], limits::kMinTimeoutMs);
  EXPECT_EQ(p["timeout_ms"]["maximum"], limits::kMaxTimeoutMs);
  const json s = p["solver"]["properties"];
  EXPECT_EQ(s["max_iterations"]["minimum"], limits::kMinMaxIterations);
  EXPECT_EQ(s["max_iterations"]["maximum"], limits::kMaxMaxIterations);
  EXPECT_EQ(s["tolerance"]["maximum"], limits::kMaxTolerance);
  EXPECT_EQ(s["method"]["enum"], json({"scp", "nlp", "auto"}));
}

TEST(ApiSchema, ResponseStatusEnumMatchesTheCodec) {
  const json e =
      Schema("plan_response.schema.json")["properties"]["status"]["enum"];
  for (const auto& name : e) {
    PlanStatus s{};
    EXPECT_TRUE(FromString(name.get<std::string>(), &s)) << name;
    EXPECT_EQ(ToString(s), name.get<std::string>());
  }
  EXPECT_EQ(e.size(), 8u);
}

// Mission helpers add <kind>_*.json examples; invalid_*.json must be
// rejected, everything else accepted, by both judges.
TEST(ApiSchema, EveryExampleDecodesAndValidates) {
  const auto schemas = AllSchemas();
  const auto files = Examples();
  ASSERT_FALSE(files.empty());
  int invalid = 0;
  for (const auto& path : files) {
    SCOPED_TRACE(path.filename().string());
    json j;
    ASSERT_NO_THROW(j = testing::ReadJsonFile(path.string()));
    const bool expect_invalid =
        path.filename().string().rfind("invalid_", 0) == 0;
    if (IsResponse(j)) {
      std::string why;
      EXPECT_TRUE(DecodePlanResponse(j, &why).has_value()) << why;
      const auto v = schemas.Check("urn:vertiplan:json:v1:plan_response", j);
      EXPECT_TRUE(v.empty()) << v.front();
      continue;
    }
    ValidationErrors errors;
    ValidatePlanRequest(j, &errors);
    if (expect_invalid) {
      ++invalid;
      EXPECT_FALSE(errors.empty());
      continue;
    }
    for (const auto& e : errors) {
      ADD_FAILURE() << e.pointer << " " << e.code << ": " << e.message;
    }
    const auto v = schemas.Check("urn:vertiplan:json:v1:plan_request", j);
    EXPECT_TRUE(v.empty()) << v.front();
    errors.clear();
    const auto decoded = DecodePlanRequest(j, &errors);
    ASSERT_TRUE(decoded.has_value());
    // Encoding fills defaults; decoding that again changes nothing more.
    const json once = EncodePlanRequest(*decoded);
    const auto again = DecodePlanRequest(once, &errors);
    ASSERT_TRUE(again.has_value());
    EXPECT_EQ(EncodePlanRequest(*again), once);
  }
  EXPECT_GE(invalid, 4);
}

TEST(ApiSchema, InvalidExamplesFailForTheDocumentedReasons) {
  const auto code_at = [](const std::string& file, const std::string& ptr) {
    ValidationErrors errors;
    ValidatePlanRequest(testing::ReadJsonFile(kDir + "/examples/" + file),
                        &errors);
    std::vector<std::string> codes;
    for (const auto& e : errors) {
      if (e.pointer == ptr) codes.push_back(e.code);
    }
    return codes;
  };
  EXPECT_EQ(code_at("invalid_unknown_mission_kind.json", "/mission/kind"),
            std::vector<std::string>{"unknown_mission_kind"});
  EXPECT_EQ(code_at("invalid_deadline_and_timeout.json", "/timeout_ms"),
            std::vector<std::string>{"mutually_exclusive"});
  EXPECT_EQ(code_at("invalid_not_an_object.json", ""),
            std::vector<std::string>{"wrong_type"});
  EXPECT_EQ(code_at("invalid_envelope_many_violations.json", "/colour"),
            std::vector<std::string>{"unknown_field"});
}

}  // namespace
}  // namespace vertiplan::api
