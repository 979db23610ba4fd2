// Seeded random mutations of a request: RunPlanBody never throws, always
// answers with a schema-valid response, and every reported pointer points
// into the request (or, for "required", at a member of an existing parent).
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "api/run_plan.h"
#include "tests/api/mini_json_schema.h"
#include "tests/api/test_requests.h"

namespace vertiplan::api {
namespace {

using nlohmann::json;

json RandomValue(std::mt19937& rng, int depth) {
  std::uniform_int_distribution<int> pick(0, depth > 2 ? 6 : 8);
  switch (pick(rng)) {
    case 0:
      return nullptr;
    case 1:
      return rng() % 2 == 0;
    case 2:
      return static_cast<std::int64_t>(rng() % 200) - 100;
    case 3:
      return std::uint64_t{rng()} << 32 | rng();
    case 4:
      return std::uniform_real_distribution<double>(-1e3, 1e3)(rng);
    case 5:
      return std::string(rng() % 80, static_cast<char>('a' + rng() % 26));
    case 6:
      return "2026-12-14T18:45:00Z";
    case 7: {
      json a = json::array();
      for (unsigned i = 0; i < rng() % 4; ++i) {
        a.push_back(RandomValue(rng, depth + 1));
      }
      return a;
    }
    default: {
      json o = json::object();
      for (unsigned i = 0; i < rng() % 4; ++i) {
        o["k" + std::to_string(rng() % 5)] = RandomValue(rng, depth + 1);
      }
      return o;
    }
  }
}

// No mission kinds at all, so no mutation can start a real solve.
class EmptyCatalog final : public MissionCatalog {
 public:
  const MissionHandler* Find(std::string_view) const override {
    return nullptr;
  }
  std::vector<const MissionHandler*> All() const override { return {}; }
};

const char* const kMembers[] = {"request_id", "site_id",    "vehicle",
                                "mission",    "solver",     "priority",
                                "deadline",   "timeout_ms", "extra~/"};

TEST(ApiRunPlanFuzz, RandomRequestsGetSchemaValidAnswersWithRealPointers) {
  testing::MiniSchema schema;
  schema.Add(testing::ReadJsonFile(
      testing::SourcePath("proto/json/v1/problem.schema.json")));
  schema.Add(testing::ReadJsonFile(
      testing::SourcePath("proto/json/v1/plan_response.schema.json")));
  const EmptyCatalog none;
  std::mt19937 rng(20261214);
  int checked_pointers = 0;
  for (int iter = 0; iter < 400; ++iter) {
    json r = testing::BaseRequest();
    r["solver"] = {{"method", "scp"}, {"max_iterations", 10}};
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < edits; ++e) {
      const std::string m = kMembers[rng() % std::size(kMembers)];
      switch (rng() % 4) {
        case 0:
          r.erase(m);
          break;
        case 1:
          if (!r["mission"].is_object()) r["mission"] = json::object();
          r["mission"]["kind"] = RandomValue(rng, 1);
          break;
        case 2:
          if (!r["solver"].is_object()) r["solver"] = json::object();
          r["solver"][m] = RandomValue(rng, 1);
          break;
        default:
          r[m] = RandomValue(rng, 0);
      }
    }
    std::string body = r.dump();
    const bool truncate = rng() % 8 == 0;
    if (truncate) body.resize(rng() % body.size());
    json out;
    ASSERT_NO_THROW(out = RunPlanBody(body, {}, RequestLimits{}, none)) << body;
    const auto v = schema.Check("urn:vertiplan:json:v1:plan_response", out);
    ASSERT_TRUE(v.empty()) << body << "\n" << out.dump(2) << "\n" << v.front();
    // No handler exists: never a made-up plan.
    ASSERT_NE(out["status"], "ok") << body;
    ASSERT_TRUE(out.contains("error")) << body;
    if (truncate) continue;
    for (const auto& e : out["error"].value("errors", json::array())) {
      const json::json_pointer ptr(e["pointer"].get<std::string>());
      if (e["code"] == "required") {
        EXPECT_TRUE(r.contains(ptr.parent_pointer())) << ptr << " " << body;
        EXPECT_FALSE(r.contains(ptr)) << ptr << " " << body;
      } else {
        EXPECT_TRUE(r.contains(ptr)) << ptr << " " << body;
      }
      ++checked_pointers;
    }
  }
  EXPECT_GT(checked_pointers, 300);
}

}  // namespace
}  // namespace vertiplan::api
