#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "api/mission_registry.h"
#include "api/missions/runway_landing.h"

namespace vertiplan::api {
namespace {

using nlohmann::json;

json ReadExample(const std::string& name) {
  std::ifstream in(std::string(VERTIPLAN_SOURCE_DIR) +
                   "/proto/json/v1/examples/" + name);
  return json::parse(in);
}

TEST(RunwayLandingApi, RegisteredAndExamplesDecode) {
  const MissionHandler* h = FindMissionHandler("runway_landing");
  ASSERT_NE(h, nullptr);
  EXPECT_EQ(h->Describe()["kind"], "runway_landing");
  for (const char* f :
       {"runway_landing_A.json", "runway_landing_B.json",
        "runway_landing_C.json", "runway_landing_state_triggered.json",
        "runway_landing_continuous_time.json", "runway_landing_obstacles.json",
        "runway_landing_crosswind_plus.json",
        "runway_landing_crosswind_minus.json"}) {
    SCOPED_TRACE(f);
    const json j = ReadExample(f);
    ValidationErrors errors;
    h->Validate(j, &errors);
    for (const auto& e : errors)
      ADD_FAILURE() << e.pointer << ": " << e.message;
    missions::RunwayLandingSpec spec;
    EXPECT_TRUE(
        RunwayLandingFromRequest(j["mission"], j["solver"], &spec, &errors));
  }
  missions::RunwayLandingSpec spec;
  ValidationErrors errors;
  RunwayLandingFromRequest(
      ReadExample("runway_landing_continuous_time.json")["mission"],
      json::object(), &spec, &errors);
  EXPECT_TRUE(spec.continuous_time);
  EXPECT_NEAR(spec.euler_rad[0], -14.0 * M_PI / 180.0, 1e-12);
}

TEST(RunwayLandingApi, ValidationNamesThePointer) {
  const json mission = {
      {"kind", "runway_landing"},
      {"alignment", "sideways"},
      {"initial_state", {{"position_m", {1, 2}}}},
      {"segments", {{"base", 1}}},
      {"obstacles",
       {{{"kind", "cylinder"}, {"center_m", {0, 0, 0}}, {"radius_m", -3}}}}};
  missions::RunwayLandingSpec spec;
  ValidationErrors errors;
  EXPECT_FALSE(RunwayLandingFromRequest(
      mission, json{{"extrapolation", 0.5}, {"rules", "fast"}}, &spec,
      &errors));
  std::set<std::string> ptrs;
  for (const auto& e : errors) ptrs.insert(e.pointer);
  for (const char* p :
       {"/mission/alignment", "/mission/initial_state/position_m",
        "/mission/segments/base", "/mission/obstacles/0/radius_m",
        "/solver/extrapolation", "/solver/rules"}) {
    EXPECT_TRUE(ptrs.count(p)) << p;
  }
  missions::RunwayLandingSpec paper;
  ValidationErrors none;
  EXPECT_TRUE(RunwayLandingFromRequest(
      {{"kind", "runway_landing"}}, json{{"rules", "paper"}}, &paper, &none));
  EXPECT_EQ(paper.rules, missions::PtrRules::kPaper);
  for (missions::PtrRules r :
       {missions::PtrRules::kPaperThenRobust, missions::PtrRules::kRobust,
        missions::PtrRules::kPaper}) {
    missions::PtrRules back = missions::PtrRules::kPaper;
    EXPECT_TRUE(missions::ParsePtrRules(missions::ToString(r), &back));
    EXPECT_EQ(back, r);
  }
  EXPECT_FALSE(missions::ParsePtrRules("Paper", &paper.rules));
}

TEST(RunwayLandingApi, SolvesACertifiedPlan) {
  PlanRequest req;
  req.request_id = "t";
  req.mission_kind = "runway_landing";
  req.mission = {{"kind", "runway_landing"},
                 {"scenario", "B"},
                 {"segments", {{"base", 10}, {"final", 5}}}};
  const PlanResponse r = RunwayLandingHandler().Solve(req, {});
  EXPECT_EQ(r.status, PlanStatus::kOk) << r.message;
  ASSERT_EQ(r.trajectory["phases"].size(), 2u);
  EXPECT_EQ(r.trajectory["phases"][1]["name"], "final_approach");
  EXPECT_EQ(r.trajectory["phases"][0]["states"]["pN"].size(), 11u);
  EXPECT_TRUE(r.certificate["passed"].get<bool>());
  EXPECT_EQ(r.report["history"].size(),
            static_cast<size_t>(r.report["iterations"].get<int>()));
  req.solver.method = Method::kNlp;
  EXPECT_EQ(RunwayLandingHandler().Solve(req, {}).status,
            PlanStatus::kNotImplemented);
}

// An updraft above the touchdown limit on w: no_solution at once, with the
// reason naming the wind and the limit, and no trajectory.
TEST(RunwayLandingApi, UpdraftWithoutATouchdownIsNoSolution) {
  PlanRequest req;
  req.request_id = "t";
  req.mission_kind = "runway_landing";
  req.mission = {{"kind", "runway_landing"},
                 {"scenario", "A"},
                 {"wind_ned_mps", {0.0, 1.0, -4.0}}};
  const PlanResponse r = RunwayLandingHandler().Solve(req, {});
  EXPECT_EQ(r.status, PlanStatus::kNoSolution) << r.message;
  EXPECT_NE(r.message.find("wind_ned_mps[2]"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("v_final[2]"), std::string::npos) << r.message;
  EXPECT_FALSE(r.trajectory.contains("phases")) << r.trajectory.dump();
}

}  // namespace
}  // namespace vertiplan::api
