#include "api/missions/cruise_descent.h"

#include <gtest/gtest.h>

#include "api/mission_registry.h"

namespace vertiplan::api {
namespace {

using nlohmann::json;

json Request(json mission, json solver = json::object()) {
  mission["kind"] = "cruise_descent";
  return {{"site_id", "a"},
          {"vehicle", "ehang184"},
          {"mission", mission},
          {"solver", solver}};
}

PlanRequest Decoded(const json& j) {
  PlanRequest r;
  r.request_id = "t";
  r.mission_kind = "cruise_descent";
  r.mission = j["mission"];
  json extra = j["solver"];
  if (extra.contains("method")) {
    r.solver.method = extra["method"] == "nlp" ? Method::kNlp : Method::kScp;
    extra.erase("method");
  }
  r.solver.extra = extra;
  return r;
}

TEST(CruiseDescentHandler, IsRegistered) {
  const MissionHandler* h = FindMissionHandler("cruise_descent");
  ASSERT_NE(h, nullptr);
  EXPECT_TRUE(h->Describe().contains("convexification"));
}

TEST(CruiseDescentHandler, ValidationGivesAbsolutePointers) {
  CruiseDescentHandler h;
  ValidationErrors e;
  h.Validate(Request({{"rta_s", -3},
                      {"vehicle", {{"mass_kg", "heavy"}}},
                      {"convexification", "cubic"},
                      {"bogus", 1}},
                     {{"mode", "fast"}}),
             &e);
  std::set<std::string> ptrs;
  for (const auto& x : e) ptrs.insert(x.pointer + " " + x.code);
  EXPECT_TRUE(ptrs.count("/mission/rta_s out_of_range"));
  EXPECT_TRUE(ptrs.count("/mission/vehicle/mass_kg wrong_type"));
  EXPECT_TRUE(ptrs.count("/mission/convexification invalid_value"));
  EXPECT_TRUE(ptrs.count("/mission/bogus unknown_field"));
  EXPECT_TRUE(ptrs.count("/solver/mode invalid_value"));
  e.clear();
  // Individually valid, together infeasible: 20.5 km in 600 s.
  h.Validate(Request({{"rta_s", 600}}), &e);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].pointer, "/mission");
  EXPECT_EQ(e[0].code, "infeasible_input");
  e.clear();
  h.Validate(Request({{"scenario", 2}}), &e);
  EXPECT_TRUE(e.empty());
}

TEST(CruiseDescentHandler, NlpSolvesProblemOneAndCarriesTheCertificate) {
  CruiseDescentHandler h;
  const PlanResponse r = h.Solve(Decoded(Request({}, {{"method", "nlp"}})), {});
  ASSERT_EQ(r.report["method"], "nlp") << r.message;
  EXPECT_EQ(r.report["nlp_status"], "solved") << r.message;
  // Table 9's measure; the SCP regression of the same scenario is 8.435e9.
  const double j = r.report["thrust_squared_integral"].get<double>();
  EXPECT_NEAR(j, 8.435e9, 0.01 * 8.435e9);
  ASSERT_EQ(r.trajectory["phases"].size(), 2u);
  EXPECT_EQ(r.trajectory["phases"][1]["T"].size(),
            r.trajectory["phases"][1]["t"].size());
  // The certificate is computed and judged, whatever its verdict.
  ASSERT_TRUE(r.certificate["passed"].is_boolean());
  EXPECT_LT(r.certificate["terminal_position_error_m"].get<double>(), 1.0);
  EXPECT_EQ(r.status == PlanStatus::kOk, r.certificate["passed"].get<bool>());
}

TEST(CruiseDescentHandler, SolvesCertifiesAndReportsProgress) {
  CruiseDescentHandler h;
  int progress = 0;
  SolveControl c;
  c.on_progress = [&](const Progress&) { ++progress; };
  const PlanResponse r = h.Solve(
      Decoded(Request(
          {{"scenario", 2}, {"segments", {{"cruise", 20}, {"descent", 20}}}})),
      c);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  EXPECT_EQ(r.certificate["passed"], true);
  EXPECT_LT(r.certificate["terminal_position_error_m"].get<double>(), 1.0);
  EXPECT_EQ(r.trajectory["phases"].size(), 2u);
  EXPECT_EQ(r.trajectory["phases"][1]["T"].size(), 21u);
  const int iters = r.report["iterations"];
  EXPECT_EQ(static_cast<int>(r.report["history"].size()), iters);
  EXPECT_EQ(progress, iters);
  EXPECT_TRUE(r.report["history"][0]["step"].contains("z"));
  EXPECT_TRUE(r.report["timings_s"].contains("conic_solve"));
}

// An arrival time the vehicle cannot meet (see scp_missions_test): the
// response is no_solution with the engine's infeasibility evidence, and still
// carries the last iterate and a (failed) certificate.
TEST(CruiseDescentHandler, UnflyableMissionIsNoSolutionWithTheEvidence) {
  CruiseDescentHandler h;
  const PlanResponse r = h.Solve(
      Decoded(Request(
          {{"initial_state",
            {{"x_m", 0}, {"z_m", 525}, {"vx_mps", 14.42}, {"vz_mps", 0}}},
           {"tod", {{"x_m", 20000}, {"z_m", 525}}},
           {"limits", {{"z_max_m", 525}}},
           {"vehicle", {{"mass_kg", 231.12}}}})),
      {});
  EXPECT_EQ(r.status, PlanStatus::kNoSolution) << r.message;
  EXPECT_EQ(r.report["scp_status"], "infeasible");
  EXPECT_NE(r.message.find("infeasible"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("virtual control"), std::string::npos);
  EXPECT_EQ(r.trajectory["phases"].size(), 2u);
  EXPECT_EQ(r.certificate["passed"], false);
  // The evidence is the virtual-control form's: the history says which form
  // each subproblem had, and the last one had slack on the defects.
  ASSERT_FALSE(r.report["history"].empty());
  EXPECT_TRUE(r.report["history"].back()["soft_defects"].get<bool>());
  EXPECT_TRUE(r.report["history"][0]["soft_path_rows"].is_boolean());
}

TEST(CruiseDescentHandler, CancelledSolveSaysSo) {
  CruiseDescentHandler h;
  SolveControl c;
  c.should_cancel = [] { return true; };
  const PlanResponse r = h.Solve(Decoded(Request({})), c);
  EXPECT_EQ(r.status, PlanStatus::kCancelled);
  EXPECT_EQ(r.certificate["passed"], false);
}

}  // namespace
}  // namespace vertiplan::api

namespace vertiplan::api {
namespace {

TEST(CruiseDescentHandler, WarmStartFromACachedPlanOfASimilarRequest) {
  CruiseDescentHandler h;
  const PlanResponse first = h.Solve(Decoded(Request({})), {});
  ASSERT_EQ(first.status, PlanStatus::kOk) << first.message;
  // A perturbed repeat: 2 % later arrival.
  const PlanRequest again = Decoded(Request({{"rta_s", 1530}}));
  const PlanResponse cold = h.Solve(again, {});
  SolveControl c;
  c.warm_start = &first.trajectory;
  const PlanResponse warm = h.Solve(again, c);
  ASSERT_EQ(cold.status, PlanStatus::kOk) << cold.message;
  ASSERT_EQ(warm.status, PlanStatus::kOk) << warm.message;
  EXPECT_EQ(warm.report["warm_start"]["used"], true) << warm.report.dump();
  EXPECT_FALSE(cold.report.contains("warm_start"));
  // The same optimum from either start, to the SCP stopping tolerance (the
  // two runs stop 9e-4 apart in J; both are certified).
  const double jc = cold.report["objective"].get<double>();
  const double jw = warm.report["objective"].get<double>();
  EXPECT_NEAR(jw, jc, 2e-3 * jc);
  EXPECT_EQ(warm.certificate["passed"], true);
  // Measured, not asserted: 33 iterations cold, 32 warm on this repeat; the
  // robust mode's radius schedule, not the guess, sets the count.
  EXPECT_LE(warm.report["iterations"].get<int>(),
            cold.report["iterations"].get<int>() + 5);
  // A cached plan that does not fit is reported, not used.
  nlohmann::json junk = {{"phases", nlohmann::json::array()}};
  c.warm_start = &junk;
  const PlanResponse refused = h.Solve(again, c);
  EXPECT_EQ(refused.status, PlanStatus::kOk);
  EXPECT_EQ(refused.report["warm_start"]["used"], false);
}

}  // namespace
}  // namespace vertiplan::api
