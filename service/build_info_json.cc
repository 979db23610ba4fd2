#include "service/build_info_json.h"

#include "service/build_info.h"

namespace vertiplan::service {

nlohmann::json BuildInfoJson() {
  namespace b = build_info;
  return {
      {"name", "vertiplan"},
      {"version", b::kVersion},
      {"git_commit", b::kGitCommit},
      {"build_type", b::kBuildType},
      {"compiler", b::kCompiler},
      {"dependencies",
       {{"eigen", b::kEigen},
        {"ipopt", b::kIpopt},
        {"cpp-httplib", b::kHttplib},
        {"nlohmann_json", b::kNlohmannJson},
        {"spdlog", b::kSpdlog},
        {"prometheus-cpp", b::kPrometheusCpp},
        {"cyclonedds", b::kCycloneDds}}},
  };
}

}  // namespace vertiplan::service
