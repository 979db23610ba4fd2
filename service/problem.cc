#include "service/problem.h"

#include "api/problem_details.h"

namespace vertiplan::service {

nlohmann::json ServiceProblem(std::string_view code, const std::string& detail,
                              const std::string& request_id,
                              const std::string& instance,
                              std::optional<std::string> pointer) {
  api::ProblemDetails p = api::MakeProblem(code, detail, request_id, instance);
  if (pointer) p.errors.push_back({*pointer, p.code, detail});
  return p.ToJson();
}

}  // namespace vertiplan::service
