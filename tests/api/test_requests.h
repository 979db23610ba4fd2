#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace vertiplan::api::testing {

// A request whose envelope is valid; its kind is documented but has no
// handler on a build without missions.
inline nlohmann::json BaseRequest() {
  return {{"site_id", "EDDF-25R"},
          {"vehicle", "ehang184"},
          {"mission", {{"kind", "cruise_descent"}}}};
}

inline nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return nlohmann::json::parse(ss.str());
}

inline std::string SourcePath(const std::string& rel) {
  return std::string(VERTIPLAN_SOURCE_DIR) + "/" + rel;
}

}  // namespace vertiplan::api::testing
