#pragma once

// A test double mission for unit tests of the service layer (never
// registered in the product): it "solves" by taking `steps` iterations of
// `step_ms` each, polling cancellation and the deadline every iteration the
// way a real solver must, and reports whether it was handed a warm start.
#include <chrono>
#include <thread>
#include <vector>

#include "api/mission_catalog.h"
#include "api/mission_handler.h"

namespace vertiplan::service::testing {

class StepMission final : public api::MissionHandler {
 public:
  std::string_view kind() const override { return "test_steps"; }
  nlohmann::json Describe() const override {
    return {{"steps", {{"type", "integer"}, {"min", 1}, {"max", 100000}}},
            {"step_ms", {{"type", "integer"}, {"min", 0}, {"max", 1000}}},
            {"outcome", {{"enum", {"ok", "no_solution"}}}}};
  }
  void Validate(const nlohmann::json& request,
                api::ValidationErrors* errors) const override {
    const auto& m = request["mission"];
    for (const char* k : {"steps", "step_ms"}) {
      if (m.contains(k) && !m[k].is_number_integer()) {
        errors->push_back(
            {std::string("/mission/") + k, "wrong_type", "must be an integer"});
      }
    }
    if (m.contains("steps") && m["steps"].is_number_integer() &&
        m["steps"].get<int>() < 1) {
      errors->push_back({"/mission/steps", "out_of_range", "must be >= 1"});
    }
    // Stands in for a physical-feasibility check (422).
    if (m.contains("impossible") && m["impossible"] == true) {
      errors->push_back({"/mission/impossible", "infeasible_input",
                         "the test mission was asked to be infeasible"});
    }
  }
  api::PlanResponse Solve(const api::PlanRequest& request,
                          const api::SolveControl& control) const override {
    const auto& m = request.mission;
    int steps = m.value("steps", 3);
    int step_ms = m.value("step_ms", 0);
    api::PlanResponse r;
    r.request_id = request.request_id;
    bool warm = control.warm_start != nullptr;
    // A warm start halves the work, like a good initial guess would.
    int todo = warm ? (steps + 1) / 2 : steps;
    int done = 0;
    for (; done < todo; ++done) {
      if (control.should_cancel && control.should_cancel()) {
        r.status = api::PlanStatus::kCancelled;
        r.message = "cancelled at iteration " + std::to_string(done);
        break;
      }
      if (control.deadline &&
          std::chrono::steady_clock::now() >= *control.deadline) {
        r.status = api::PlanStatus::kDeadline;
        r.message = "deadline at iteration " + std::to_string(done);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(step_ms));
      if (control.on_progress)
        control.on_progress({done + 1, 1.0 / (done + 1)});
    }
    if (done == todo) {
      r.status = m.value("outcome", "ok") == "ok"
                     ? api::PlanStatus::kOk
                     : api::PlanStatus::kNoSolution;
      r.message = "done";
    }
    r.trajectory = {{"iterations_done", done},
                    {"seeded_from", warm ? *control.warm_start : nullptr}};
    r.report = {{"iterations", done}};
    r.certificate = {{"passed", r.status == api::PlanStatus::kOk}};
    return r;
  }
};

class StepCatalog final : public api::MissionCatalog {
 public:
  const api::MissionHandler* Find(std::string_view kind) const override {
    return kind == mission_.kind() ? &mission_ : nullptr;
  }
  std::vector<const api::MissionHandler*> All() const override {
    return {&mission_};
  }

 private:
  StepMission mission_;
};

inline const StepCatalog& Steps() {
  static const StepCatalog catalog;
  return catalog;
}

// A valid v1 request for the test mission.
inline nlohmann::json StepRequest(const std::string& id, int steps, int step_ms,
                                  const std::string& site = "VP-A") {
  nlohmann::json j = {
      {"site_id", site},
      {"vehicle", "ehang184"},
      {"mission",
       {{"kind", "test_steps"}, {"steps", steps}, {"step_ms", step_ms}}}};
  if (!id.empty()) j["request_id"] = id;
  return j;
}

}  // namespace vertiplan::service::testing
