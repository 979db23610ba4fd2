#include "service/api_pipeline.h"

#include "api/problem_details.h"
#include "api/request_validation.h"
#include "api/run_plan.h"

namespace vertiplan::service {

Pipeline::Verdict ApiPipeline::Validate(const nlohmann::json& request) const {
  api::ValidationErrors errors;
  api::ValidatePlanRequest(request, &errors, missions_);
  Verdict v;
  if (errors.empty()) return v;
  std::string id;
  if (request.contains("request_id") && request["request_id"].is_string()) {
    id = request["request_id"].get<std::string>();
  }
  api::ProblemDetails p = api::MakeValidationProblem(errors, id, "/v1/plans");
  v.http_status = p.status;
  v.problem = p.ToJson();
  return v;
}

nlohmann::json ApiPipeline::Run(const nlohmann::json& request,
                                const api::SolveControl& control) const {
  return api::RunPlan(request, control, missions_);
}

nlohmann::json ApiPipeline::Missions() const {
  return api::DescribeMissions(missions_);
}

}  // namespace vertiplan::service
