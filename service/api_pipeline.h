#pragma once

#include "api/mission_catalog.h"
#include "service/pipeline.h"

namespace vertiplan::service {

// The product pipeline: api::ValidatePlanRequest for admission and
// api::RunPlan for the solve, over a mission catalog (the built-in one in
// the daemon; unit tests may pass their own).
class ApiPipeline : public Pipeline {
 public:
  explicit ApiPipeline(
      const api::MissionCatalog& missions = api::BuiltinMissions())
      : missions_(missions) {}

  Verdict Validate(const nlohmann::json& request) const override;
  nlohmann::json Run(const nlohmann::json& request,
                     const api::SolveControl& control) const override;
  nlohmann::json Missions() const override;

 private:
  const api::MissionCatalog& missions_;
};

}  // namespace vertiplan::service
