// vtol_takeoff / vtol_landing handlers: parameter validation with field
// pointers, registry, examples, and the response of a short real solve.
#include <gtest/gtest.h>

#include <string>

#include "api/mission_registry.h"
#include "api/missions/vtol_landing.h"
#include "api/missions/vtol_takeoff.h"
#include "api/plan_codec.h"
#include "api/request_validation.h"
#include "tests/api/mini_json_schema.h"
#include "tests/api/test_requests.h"

namespace vertiplan::api {
namespace {

using nlohmann::json;

json Request(const std::string& kind, json mission = json::object(),
             json solver = json::object()) {
  mission["kind"] = kind;
  json r = {{"site_id", "vertiport-00"},
            {"vehicle", "tiltwing"},
            {"mission", mission}};
  if (!solver.empty()) r["solver"] = solver;
  return r;
}

std::vector<std::string> Pointers(const MissionHandler& h, const json& r) {
  ValidationErrors errors;
  h.Validate(r, &errors);
  std::vector<std::string> out;
  for (const auto& e : errors) out.push_back(e.pointer + " " + e.code);
  return out;
}

TEST(ApiVtol, BothKindsAreRegisteredAndDescribed) {
  for (const char* kind : {"vtol_takeoff", "vtol_landing"}) {
    const MissionHandler* h = FindMissionHandler(kind);
    ASSERT_NE(h, nullptr) << kind;
    const json d = h->Describe();
    EXPECT_EQ(d["kind"], kind);
    EXPECT_EQ(d["vehicle"], "tiltwing");
    EXPECT_TRUE(d["parameters"].contains("volume"));
    EXPECT_TRUE(d["parameters"].contains("guess"));
  }
}

TEST(ApiVtol, TakeoffParametersAreCheckedWithFieldPointers) {
  const VtolTakeoffHandler h;
  EXPECT_TRUE(Pointers(h, Request("vtol_takeoff")).empty());
  EXPECT_EQ(Pointers(h, Request("vtol_takeoff", {{"v_toss_mps", 0.5}})),
            std::vector<std::string>{"/mission/v_toss_mps out_of_range"});
  EXPECT_EQ(Pointers(h, Request("vtol_takeoff", {{"waypoint_m", {1, 2}}})),
            std::vector<std::string>{"/mission/waypoint_m wrong_type"});
  EXPECT_EQ(Pointers(h, Request("vtol_takeoff", {{"hover_m", 15.5}})),
            std::vector<std::string>{"/mission/hover_m unknown_field"});
  EXPECT_EQ(Pointers(h, Request("vtol_takeoff", {{"volume", {{"d_m", "8"}}}})),
            std::vector<std::string>{"/mission/volume/d_m wrong_type"});
  EXPECT_EQ(Pointers(h, Request("vtol_takeoff", {{"guess", "magic"}})),
            std::vector<std::string>{"/mission/guess invalid_value"});
  // A descent to the waypoint breaks the spec's rule, named by field.
  EXPECT_EQ(
      Pointers(h, Request("vtol_takeoff", {{"waypoint_m", {2000, 600, -100}}})),
      std::vector<std::string>{"/mission/waypoint_m invalid_value"});
  EXPECT_EQ(Pointers(h, Request("vtol_takeoff", json::object(),
                                {{"intervals", {8, 8}}})),
            std::vector<std::string>{"/solver/intervals wrong_type"});
  EXPECT_EQ(Pointers(h, Request("vtol_takeoff", json::object(),
                                {{"intervals", {8, 8, 1, 8}}})),
            std::vector<std::string>{"/solver/intervals/2 out_of_range"});
  missions::VtolTakeoffSpec spec;
  missions::VtolGuessKind guess;
  missions::VtolSolveOptions options;
  ValidationErrors errors;
  ASSERT_TRUE(
      VtolTakeoffFromRequest({{"kind", "vtol_takeoff"},
                              {"waypoint_m", {2600, 900, -420}},
                              {"waypoint_heading_deg", 90},
                              {"guess", "straight_line"}},
                             {{"intervals", {6, 6, 8, 8}}, {"tolerance", 1e-4}},
                             &spec, &guess, &options, &errors));
  EXPECT_EQ(spec.waypoint_n.x(), 2600.0);
  EXPECT_NEAR(spec.waypoint_heading_rad, M_PI / 2, 1e-12);
  EXPECT_EQ(guess, missions::VtolGuessKind::kStraightLine);
  EXPECT_EQ(options.intervals, (std::vector<int>{6, 6, 8, 8}));
  EXPECT_EQ(options.full_tolerance, 1e-4);
}

TEST(ApiVtol, LandingParametersAreCheckedWithFieldPointers) {
  const VtolLandingHandler h;
  EXPECT_TRUE(Pointers(h, Request("vtol_landing")).empty());
  EXPECT_EQ(Pointers(h, Request("vtol_landing", {{"v_ref_mps", 90}})),
            std::vector<std::string>{"/mission/v_ref_mps out_of_range"});
  EXPECT_EQ(
      Pointers(h, Request("vtol_landing", {{"start_m", {1000, 0, -200}}})),
      std::vector<std::string>{"/mission/start_m invalid_value"});
  EXPECT_EQ(Pointers(h, Request("vtol_landing", {{"waypoint_m", {1, 2, 3}}})),
            std::vector<std::string>{"/mission/waypoint_m unknown_field"});
}

TEST(ApiVtol, ExamplesValidateThroughTheEnvelopeAndTheHandler) {
  const std::string dir = testing::SourcePath("proto/json/v1/examples/");
  for (const char* f :
       {"vtol_takeoff_paper.json", "vtol_takeoff_changed_waypoint.json",
        "vtol_landing_paper.json"}) {
    const json r = testing::ReadJsonFile(dir + f);
    ValidationErrors errors;
    ValidatePlanRequest(r, &errors);
    for (const auto& e : errors) ADD_FAILURE() << f << " " << e.pointer;
  }
}

TEST(ApiVtol, ScpIsRefusedAndAShortSolveEncodesAValidResponse) {
  const VtolLandingHandler h;
  ValidationErrors errors;
  json r = Request("vtol_landing", {{"guess", "straight_line"}},
                   {{"method", "nlp"},
                    {"divide_and_conquer", false},
                    {"intervals", {3, 3}},
                    {"max_iterations", 2}});
  auto req = DecodePlanRequest(r, &errors);
  ASSERT_TRUE(req.has_value());
  PlanRequest scp = *req;
  scp.solver.method = Method::kScp;
  EXPECT_EQ(h.Solve(scp, {}).status, PlanStatus::kNotImplemented);
  const PlanResponse resp = h.Solve(*req, {});
  // Two iterations from a straight line: an iterate, not a plan.
  EXPECT_EQ(resp.status, PlanStatus::kNotConverged) << resp.message;
  ASSERT_TRUE(resp.trajectory.contains("phases"));
  EXPECT_EQ(resp.trajectory["phases"].size(), 2u);
  EXPECT_EQ(resp.trajectory["phases"][0]["states"]["Z"].size(), 4u);
  EXPECT_EQ(resp.report["stages"].size(), 1u);
  EXPECT_EQ(resp.report["stages"][0]["iterations"], 2);
  EXPECT_EQ(resp.certificate["passed"], false);
  EXPECT_EQ(resp.report["phases"].size(), 2u);
  testing::MiniSchema s;
  const std::string dir = testing::SourcePath("proto/json/v1/");
  for (const char* f : {"plan_request.schema.json", "plan_response.schema.json",
                        "problem.schema.json"}) {
    s.Add(testing::ReadJsonFile(dir + f));
  }
  const auto v =
      s.Check("urn:vertiplan:json:v1:plan_response", EncodePlanResponse(resp));
  EXPECT_TRUE(v.empty()) << v.front();
}

}  // namespace
}  // namespace vertiplan::api
